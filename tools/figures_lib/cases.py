"""The figures and their producing commands: per NAME its cases (CASES, the command of
each), the files a command reads (INPUTS), its page (PAGES), the file a block is
written from (PRODUCT) and the exit codes of a run whose files stand (finished)."""

import os

from docblock import ROOT

TOOL = "tools/figures"
ADVROAD = os.path.join(ROOT, "build", "tools", "advroad", "advroad")

# The producing commands: case name -> arguments after the program. {out} is the case's
# folder. Sizes are what the pages describe; each run takes minutes on two free cores.
FALSIFY_COMMON = ["--seed", "1", "--jobs", "2"]
FALSIFY_ROADS = ["--hold-min", "3", "--hold-max", "12", "--time-limit", "25"]
FALSIFY_LEADER = ["--time-limit", "30", "--braking-window", "20"]
# (space, variant, horizon [s], budget): the braking envelope with the full
# budget at 2 s (about 7 to 20 min each on two free cores) and at 9 s (about 1.2
# evaluations per second, the leader fewer: about 30 min each), the paper's variants with
# a tenth of it at 2 s and dd-adaptive with less at 9 s; about 2.5 h in all.
NETWORK = ["--network", "models/nndk_elu_3x16.json"]  # nndk-adaptive's model (none in config/mpc.yaml)
PAPER_VARIANTS = ["none", "zero-velocity", "dd-fixed", "dd-adaptive", "nndk-adaptive"]
FALSIFY_RUNS = ([(space, "dd-envelope", 2, 2000) for space in ("road", "reactive", "leader")]
                + [(space, v, 2, 200) for v in PAPER_VARIANTS for space in ("road", "reactive")]
                + [("leader", "dd-adaptive", 2, 200)]
                + [(space, "dd-envelope", 9, 2000) for space in ("road", "reactive", "leader")]
                + [(space, "dd-adaptive", 9, 100) for space in ("road", "reactive")])
CASES = {
    "fleet": {
        "bench": ["tools/bench_fleet", "--counts", "1,5,20,50", "--sim-s", "10", "--out", "{out}"],
    },
    "leader-stress": {
        "dd-envelope": ["advroad", "stress", "--leader", "--variants", "dd-envelope", "--roads", "20", "--length", "120",
                        "--run-up", "10", "--seed", "2", "--horizon-s", "2", "--jobs", "2", "--out", "{out}"],
    },
    "falsify": {
        f"{space}-{variant}-{horizon:g}s": ["advroad", "falsify", "--space", space, "--variant", variant,
                                            "--budget", str(budget), "--horizon-s", f"{horizon:g}", *FALSIFY_COMMON,
                                            *(FALSIFY_LEADER if space == "leader" else FALSIFY_ROADS),
                                            *(NETWORK if variant == "nndk-adaptive" else []), "--out", "{out}"]
        for space, variant, horizon, budget in FALSIFY_RUNS
    },
}
# The worked example of docs/networks.md: SUMO's grid6 game network, as Debian installs it.
GRID6_NET = "/usr/share/sumo/tools/game/grid6/grid6.net.xml"
GRID6_ROUTE = "[left_in, gneE16, left0to0/0, 0/0to1/0, 1/0to2/0, 2/0toright0, gneE24, right_out]"


def grid6_scenario(name, lane, traffic=False):
    routes = "  routes: /usr/share/sumo/tools/game/grid6/grid6.rou.xml\n" if traffic else ""
    return (f"name: {name}\nsumo:\n  net: {GRID6_NET}\n{routes}ego:\n  route: {GRID6_ROUTE}\n  lane: {lane}\n"
            f"end:\n  time_limit_s: 120\noutputs:\n  dir: out/{name}\n")


CASES.update({
    "startup": {"bench": ["tests/install/bench_startup.sh", "{advroad}", "20"]},
    "networks-lane-change": {"lane-1": ["advroad", "run", "grid6.yaml"]},
    "networks-run": {"lane-0": ["advroad", "run", "grid6.yaml"]},
    "networks-traffic": {"dd-adaptive": ["advroad", "run", "grid6.yaml"],
                         "dd-envelope": ["advroad", "run", "grid6.yaml", "--terminal", "dd-envelope", "--out", "out/env"]},
    "networks-compare": {"compare": ["advroad", "compare", "grid6.yaml", "--variants",
                                     "dd-fixed@2,dd-adaptive@2,dd-envelope@2", "--out", "out/grid6-compare"]},
})
# Bologna's "acosta" scenario with its own traffic, as the test run.foreign_net.acosta
# drives it (tests/plugin/CMakeLists.txt), and the same with SUMO's traffic thinned.
ACOSTA = "/usr/share/sumo/tools/sumolib/scenario/scenarios/RealWorld/acosta"
ACOSTA_SCALE = '  args: [--scale, "0.25"]\n'


def acosta_scenario(thinned):
    files = lambda *names: "[" + ", ".join(f"{ACOSTA}/{n}" for n in names) + "]"
    return (f"name: acosta-bologna\nsumo:\n  net: {ACOSTA}/acosta_buslanes.net.xml\n"
            f"  additional: {files('acosta_vtypes.add.xml', 'acosta_bus_stops.add.xml', 'acosta_tls.add.xml')}\n"
            f"  routes: {files('acosta.rou.xml', 'acosta_busses.add.xml')}\n{ACOSTA_SCALE if thinned else ''}"
            "ego:\n  from: \"78[0]\"\n  to: 134b\ncontroller:\n  terminal: dd-envelope\n  horizon_s: 2.0\n"
            "end:\n  time_limit_s: 260\noutputs:\n  fcd: false\n")


CASES["networks-bologna"] = {
    f"{traffic}{driver}": ["advroad", "run", f"{'acosta-scale' if traffic == 'scale' else 'acosta'}.yaml",
                           *(["--ego-driver", "sumo"] if driver else []), "--out", f"out/{traffic}{driver}"]
    for traffic in ("all", "scale") for driver in ("", "-sumo")}
# SUMO's spreewaldring racing circuit (an OpenStreetMap import, lanes for `vip` only):
# its main loop, as the test run.routing.spreewald_loop drives it, and the two-lane link
# road from the pits to its hairpin, from past its junction 1774846062 (which refuses
# the whole link road: docs/networks.md, Junctions).
SPREEWALD = "/usr/share/sumo/tools/game/racing/spreewaldring.net.xml"
SPREEWALD_LOOP = '["172927073#2", "172927073#3", "172927073#4", "172927073#5", "172927073#6", "172927073#7"]'


def spreewald_scenario(name, route, time_limit):
    return (f"name: {name}\nsumo:\n  net: {SPREEWALD}\nego:\n  vclass: vip\n{route}"
            f"end:\n  time_limit_s: {time_limit}\noutputs:\n  fcd: false\n")


CASES["networks-osm-circuit"] = {
    "dd-adaptive": ["advroad", "run", "spreewald.yaml", "--out", "out/dd-adaptive"],
    "dd-envelope": ["advroad", "run", "spreewald.yaml", "--terminal", "dd-envelope", "--out", "out/dd-envelope"],
    "hairpin": ["advroad", "run", "spreewald-link.yaml", "--terminal", "dd-envelope", "--out", "out/hairpin"]}
# Files a case's command reads, written into its folder (its current folder) first.
INPUTS = {"networks-lane-change": {"grid6.yaml": grid6_scenario("grid6", 1)},
          "networks-run": {"grid6.yaml": grid6_scenario("grid6", 0)},
          "networks-traffic": {"grid6.yaml": grid6_scenario("grid6-traffic", 0, traffic=True)},
          "networks-compare": {"grid6.yaml": grid6_scenario("grid6", 0)},
          "networks-bologna": {"acosta.yaml": acosta_scenario(False), "acosta-scale.yaml": acosta_scenario(True)},
          "networks-osm-circuit": {
              "spreewald.yaml": spreewald_scenario("spreewald-loop", f"  route: {SPREEWALD_LOOP}\n", 500),
              "spreewald-link.yaml": spreewald_scenario("spreewald-link", '  from: "165986119#1"\n  to: "165986119#3"\n',
                                                        120)}}
NETWORKS = [n for n in CASES if n.startswith("networks-")]
# Blocks whose "run" reads a committed file (the run that wrote it takes hours and its
# other outputs are not committed): the case's command is that file, copied as it is.
COMMITTED = {"nndk-model": "models/nndk_elu_3x16.metrics.json"}
CASES["nndk-model"] = {"committed": [COMMITTED["nndk-model"]]}
# The committed network against grid kernels at 20 unseen kmax, with the command's
# defaults (docs/nndk.md, "Results: committed model at 20 unseen kmax").
CASES["nn-certify"] = {"certify": ["advroad", "nn-certify", "models/nndk_elu_3x16.json", "--out", "{out}"]}
# A block written from another figure's runs (the README's excerpt of the falsifier's
# table): `run NAME` runs that figure and writes both; `run` of the reader only writes.
READS = {"falsify-summary": "falsify"}
CASES["falsify-summary"] = CASES["falsify"]
PAGES = {"fleet": "docs/fleet.md", "leader-stress": "docs/design/guarantee.md", "falsify": "docs/falsify.md",
         "falsify-summary": "README.md",
         "startup": "docs/install.md", "nndk-model": "docs/nndk.md", "nn-certify": "docs/nndk.md",
         **{n: "docs/networks.md" for n in NETWORKS}}
# A case's product: a file the command writes, or (CAPTURED) what it prints.
PRODUCT = {"fleet": "bench_fleet.json", "leader-stress": "stress.json", "falsify": "falsify.json",
           "falsify-summary": "falsify.json",
           "startup": "startup.txt", "nndk-model": os.path.basename(COMMITTED["nndk-model"]),
           "nn-certify": "certify.json",
           **{n: "transcript.txt" for n in NETWORKS}}
CAPTURED = {"startup", *NETWORKS}
# Exit codes of a run whose files stand: 1 is a run that ended with a finding (a
# departure, a collision), which is what these pages report; the lane-change example
# shows the error a scenario the network cannot drive gets.
FINISHED = (0, 1)
EXIT_CODES = {"networks-lane-change": (2,), "networks-run": (0,), "networks-traffic": (0, 1), "networks-compare": (0,),
              "networks-bologna": (0, 1), "networks-osm-circuit": (0, 1), "startup": (0,), "nndk-model": (0,), "nn-certify": (0,)}


def finished(name):
    return EXIT_CODES.get(name, FINISHED)
