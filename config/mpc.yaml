# Path-following MPC (SPEC sections 3 and 5). Every value below is also the built-in
# default (src/mpc/mpc_config.hpp); a test checks that the two agree. Unknown keys
# (and unknown Ipopt options) are errors.
#
# The figures given below as reasons come from warm solves of tests/mpc/bench_mpc.cpp
# (alternating R = 60 m / R = 30 m bends, limit 15 m/s, dd-adaptive) unless stated:
# Ipopt iterations, which do not depend on the machine, and CPU times on 2 cores,
# which do (about +-20 % between runs). Current solve times: docs/results.md, and
# bench_mpc itself. Why each value was chosen, and what was tried instead:
# docs/design/solver.md and docs/design/tried.md.
mpc:
  horizon_s: 2.0          # prediction horizon [s]; N = horizon_s / ts (paper: 2, 9, 14 s)
  ts: 0.05                # sampling time [s] (SPEC: 0.05)
  terminal: dd-adaptive   # none | zero-velocity | dd-fixed | dd-adaptive | nndk-adaptive

  # The linear solver of Ipopt's KKT systems: ldlt | mumps.
  # ldlt:  advroad's sparse LDL^T (src/mpc/sparse_ldlt.hpp), put in place of Ipopt's
  #        Pardiso interface's library (src/mpc/ipopt_interposition.hpp). MUMPS, the
  #        only sparse solver Debian's Ipopt has, spends most of its time in per-call
  #        overhead on systems this small: with ldlt an Ipopt iteration takes about a
  #        third of the time, and the iterations are the same. Checked at start-up by
  #        solving a small problem; if the binding is not in effect (see the header for
  #        when), a warning and mumps.
  # mumps: Ipopt's MUMPS, with the mumps_* options below.
  linear_solver: ldlt

  # Z_DD's v_bar = min(v_cap, lowest speed limit in Algorithm 1's look-ahead window),
  # so that the terminal state also respects limits beyond the horizon; false: v_cap.
  terminal_speed_from_limits: true
  speed_limit_sample_step: 1.0   # [m] sampling of the (piecewise-constant) limit

  # A converged point is accepted only if every bound and constraint holds within this
  # absolute tolerance (checked by the controller, not taken from Ipopt); otherwise
  # the fallback (the backup manoeuvre, tracked by feedback) applies.
  feasibility_tol: 1e-5

  # Speed bounds (per-node limits, Z_DD's v_bar and kmax) are never set below
  # v_0 - b t, b = fraction * a_max. A tighter bound than braking within the horizon
  # can reach (a bend entering the look-ahead at speed: with one-sided kmax the Z_DD
  # speed drops at once) would make the NLP infeasible and hand control to the
  # fallback; relaxed, the MPC brakes as hard as b allows (result.terminal_relaxed)
  # until the true bound is reachable. 0.8 leaves a fifth of the budget for steering.
  # Measured, N = 40: 14 fallbacks in 48 steps without it, none with it.
  # dd-envelope's backup brakes with what U(v) leaves less (1 - fraction) a_max, the
  # same reserve for the plant's mismatch (src/mpc/braking_envelope.hpp).
  feasibility_brake_fraction: 0.8

  # The NLP plans with U(v) and Z_DD's speed bound at this fraction of a_max (a
  # smaller a_max still gives a discriminating domain); a failed solve is repeated
  # once with the full a_max before the fallback. Without the margin, a plan riding
  # U(v)'s boundary into a bend is infeasible for the plant's actual state at the
  # next step (model mismatch) and Ipopt fails for tens of steps; measured on a
  # synthetic road with R = 200/60/25 m bends (tests/nndk): 1.0 -> 8 (dd-adaptive) and
  # 100+ (nndk-adaptive, ending in the fail-safe policy) failed steps.
  planning_accel_fraction: 0.9

  # A full-a_max solve (the car outside the margin) bounds node k's speed by
  # max(sqrt(a_margin / |kappa(s_k)|), v_0 - b_r t_k), b_r = this fraction of a_max,
  # so that its plan brakes back inside the margin; without it the plan postpones its
  # braking to the horizon's end every step and the car holds the full a_max through
  # a long bend. Country road (2 s, dd-adaptive), without -> with: Ipopt iterations
  # per step 5.64 -> 4.64, mean solve 6.6 -> 5.5 to 5.85 ms, 0 fallbacks either way;
  # a bend entered above the margin (tests/sim: FullAccelerationPlans...) 8.98 ->
  # 8.62 m/s late in the bend.
  recovery_brake_fraction: 0.2

  # Warm start (one step after a solve): the previous solution without its first stage,
  # plus one new stage. Up to this horizon the new stage is inserted before the plan's
  # final braking phase (shaped by the terminal set, it follows the end of the
  # horizon); for longer horizons it is appended at the end (the plan's braking there
  # follows the road). Iterations per solve, appended -> inserted: N = 40 3.8 -> 3.2;
  # N = 180 3.7 -> 5.5, N = 280 3.7 -> 4.8 (hence the limit).
  warm_start_insertion_max_horizon_s: 4.0

  # When the start is the model rolled out (the first step; after a fail-safe episode
  # at a long horizon), not a previous optimum, a failed first solve is repeated with
  # Ipopt's mu_init at this value before the full-a_max retry (ipopt.mu_init below suits
  # warm starts). Neither alone converges everywhere (docs/design/tried.md, measured on
  # a development version of the cold start): each refused some of the falsifier's 9 s
  # starts, and 1e-3 alone never started a car at rest at 14 s on a 55 m road.
  cold_start_mu_init: 1e-3

  # Road rows of nodes whose car corners keep more than this margin [m] to the lane
  # edges at the warm start are left out of the NLP; at the solution they must still
  # hold with 1 cm to spare, else they are added and the solve repeated (exact: an
  # omitted row that holds strictly has a zero multiplier). Same iterations, CPU per
  # solve: N = 40 5.4 -> 3.6 ms, N = 180 19.2 -> 11.7 ms, N = 280 31.6 -> 19.7 ms.
  # 0 keeps all rows.
  road_screening_margin: 0.3

  # The fallback (every step without an accepted solve) and the fail-safe policy: the
  # braking envelope's backup manoeuvre tracked from the measured state
  # (src/mpc/backup_tracker.hpp): steady-state steering for the curvature at s plus
  # proportional-derivative terms that hold d at the backup's offset (the d measured
  # at the episode's first fallback step, clamped into the Z_DD band of the narrowest
  # lane within Algorithm 1's stopping window ahead) with mu -> 0, braking with
  # f sqrt(a_plan^2 - a_lat^2). Gains scheduled
  # with the speed so that d - d_b follows a second-order response:
  backup:
    natural_frequency: 1.5  # [rad/s], in (0, 0.2 / ts]
    damping: 1.0            # in [0.3, 3]
    min_speed: 2.0          # [m/s] the gains' speed is held at or above it (> 0)

  # glibc M_TOP_PAD [MB], process-wide, for mpc.linear_solver mumps: MUMPS frees its
  # workspace after every factorisation and glibc trims the heap, so each
  # factorisation page-faults it back in. N = 280: 54,600 -> 1,900 page faults per
  # 100 solves, about 20 % less CPU. 0 leaves malloc alone.
  malloc_top_pad_mb: 16

  # The paper gives no weights. Chosen for smooth path following at 20 Hz:
  # - q_progress 10 on s_{N+1} dominates the comfort terms, so the car drives at the
  #   speed limit / the Z_DD speed / U(v) (a maximum-progress planner, as in the paper);
  # - q_d 10 keeps the corner cutting that the progress reward favours (ds grows with
  #   d kappa) to about 0.2 m in an R = 30 m bend at 10 m/s;
  # - the steering-rate weight dominates (500: 0.01 rad per step costs 0.05), the
  #   acceleration-rate weight is low enough (2) for the zero-velocity baseline to reach
  #   2.7 m/s of its theoretical 3.2 m/s with a 2 s horizon (q_da 5: 2.5 m/s);
  # - q_lat, q_long small: U(v) bounds the accelerations, these only break ties;
  # - terminal weights 10x the stage weights (paper: "increased").
  weights:
    q_d: 10.0             # d^2 [1/m^2]
    q_mu: 10.0            # mu^2 [1/rad^2]
    q_lat: 0.01           # (v^2 tan(delta)/L)^2
    q_long: 0.01          # a^2
    q_ddelta: 500.0       # (delta_k - delta_{k-1})^2
    q_da: 2.0             # (a_k - a_{k-1})^2
    q_progress: 10.0      # -s_{N+1}
    q_d_terminal: 100.0   # d_{N+1}^2
    q_mu_terminal: 100.0  # mu_{N+1}^2 (mu_{N+1} = 0 in Z_DD)

  # Algorithm 1: kmax = max |kappa| over [s_T, s_T + factor * s_stop(v_T)].
  adaptive_kmax:
    lambda: 0.02                # weight of the new value per step: decay time constant
                                # ts / lambda = 2.5 s after a bend has left the window
    stop_distance_factor: 1.5   # the paper's 1.5
    # one-sided: rise at once to a larger kmax, decay with lambda (never below the true
    #            maximum ahead: conservative, SPEC section 5).
    # paper:     kmax_t = (1 - lambda) kmax_{t-1} + lambda kmax in both directions.
    smoothing: one-sided
    # The NLP's kmax follows the smoothed value up at once but down only in steps of
    # this relative size (never below it): a terminal set that moves every step costs
    # Ipopt iterations every step.
    decay_quantum: 0.05

  nndk:
    network_file: ""      # e.g. models/nndk_elu_3x16.json; empty: nndk-adaptive is
                          # refused ("no network file given"). The network's cut-off
                          # (h_nn >= cutoff) and kmax range (SPEC 5: a smaller kmax is
                          # raised to kmax_min, above kmax_max the terminal set is Z_DD)
                          # are read from the model file.

  # dd-envelope, the braking-envelope terminal set (SPEC section 8.1): v_{N+1} below
  # the largest speed V(s) from which braking within U(v), steering along the road at
  # mu = 0, respects every bend, speed limit and obstacle known ahead.
  envelope:
    # What lies beyond the road loaded so far: stop (the car must be able to stop
    # before it; sound against anything, also the route's end) | adversarial-road
    # (the paper's assumption: |kappa| <= kmax_unknown, no obstacle and no lower limit
    # beyond; sound only under it).
    beyond_known: stop
    kmax_unknown: 0.2     # [1/m] adversarial-road's curvature bound (<= the steering
                          # limit's tan(delta_max) / (L + d_max tan(delta_max)) ~ 0.23)
    grid_spacing_m: 1.0   # [m] grid of V(s)'s backward pass, in (0, 1]
    # Every inner node of a plan within braking at feasibility_brake_fraction * a_plan
    # of the road's end or an obstacle (src/mpc/envelope_stop_piece.hpp), not only the
    # terminal node within V: a tightening that keeps the car inside the envelope at a
    # long horizon. Off: country road, dd-envelope at 9 s, 164 -> 513 fallback steps
    # (Ipopt's iteration limit with a feasible candidate; docs/design/guarantee.md).
    inner_stop_line: false
    # [s] every node of a plan later than this along the horizon lies within V of the
    # road's bends and limits too, not only x_{N+1} (the node's speed bound, evaluated at
    # the warm start's s_k like the speed limits): from there on the backup manoeuvre is
    # a safe continuation of the plan, so the fallback after a failed solve has one.
    # Without it a 9 s plan crossed a slalom at twice V, cutting across the lane, and the
    # plant's mismatch left the fallback no way back (falsifier, road space at 9 s: 15 of
    # 222 evaluations left the road; docs/falsify.md). 0: off; horizons up to it are not
    # changed.
    inner_from_s: 2.0
    # [s] from the first input later than this along the horizon, the plan brakes at
    # most at feasibility_brake_fraction * a_plan (the envelope's braking on a straight;
    # a bound on a_k): with x_{N+1} within V the nodes before it lie within V of the stops
    # too (the envelope's comparison argument), and the first inner_brake_from_s seconds
    # keep the rest of U(v) for the plant's mismatch. Without it the plans of long
    # horizons brake for a stop with all of a_plan, above V: country road at 14 s, 164
    # fallback steps at the route's end; with it from 2 s 77, from 0.5 s 4
    # (docs/design/guarantee.md). The plans then brake harder in their first seconds
    # (up to a_plan), and the fallback brakes at least as the plan did at the same node
    # (mpc/fallback_policy.hpp). 0: off.
    inner_brake_from_s: 0.5
    # [1/m] per node: w (s_1 + ... + s_{N+1}) added to the cost while the rest set
    # (v_{N+1} = 0) is the terminal set, small against q_progress: v_k >= 0 at the
    # plan's resting nodes then has a clear multiplier (src/mpc/rest_progress_piece.hpp);
    # a cost term only. 0: off. 0.05 takes the fallbacks on the leader roads (advroad
    # stress --leader, 20 roads) from 10 to 0, but at a road's end the car then comes
    # to rest 1 to 5 m short of it (docs/design/tried.md).
    rest_progress_penalty: 0.0

  # Ipopt 3.11.9 options, applied in this order (any Ipopt option may be added here).
  ipopt:
    print_level: 0
    sb: "yes"
    # (linear_solver is mpc.linear_solver above.)
    # MUMPS (mpc.linear_solver mumps, and ldlt's fallback): no permuting / scaling
    # (the KKT matrix is well scaled; 13 -> 8 ms at N = 40), AMF ordering. ms per
    # Ipopt iteration, city road (differences under 10 % are noise): N = 40 AMD 1.00 /
    # 1.04, AMF 0.94 / 0.98, METIS 0.97 / 0.97, QAMD 1.04 / 1.06 (country road: AMD
    # 1.04 / 1.07, AMF 0.99 / 0.99); N = 180 AMD 3.33 / 3.16 / 3.24, AMF 2.86 / 3.38 /
    # 2.90, METIS 2.91; N = 280 AMD 5.23, AMF 4.22. (SCOTCH and PORD: 2x slower.)
    mumps_permuting_scaling: 0
    mumps_scaling: 0
    mumps_pivot_order: 2
    mumps_mem_percent: 100
    # tol 1e-5 instead of 1e-6: at mu = 1e-6 the barrier problem already meets 1e-5,
    # tol 1e-6 forces a further mu reduction (N = 280: 6.9 -> 2.3 iterations per solve).
    # Feasibility is kept tight (constr_viol_tol) and checked by the controller.
    tol: 1e-5
    constr_viol_tol: 1e-8
    # An "acceptable" point (acceptable_tol held for acceptable_iter iterations, when
    # the tight tolerances are not reached) must also be feasible within
    # mpc.feasibility_tol, else the controller refuses it and the step is a fallback:
    # Ipopt's default 1e-2 let such points through (both constraint tolerances are
    # checked against feasibility_tol at load). Country road, dd-envelope at 2 s: 1
    # fallback (an acceptable point at the route-end stop) -> 0; the other runs of
    # both roads at 2 s and country dd-envelope at 9 s unchanged.
    acceptable_constr_viol_tol: 1e-6
    # Ipopt relaxes every bound by this factor times the bound's magnitude and moves
    # the final point back inside the variables' bounds, leaving the dynamics rows off
    # by as much (Ipopt 3.11 does not cap the relaxation at constr_viol_tol). The
    # bounds on s are path coordinates: at the default 1e-8 a stop 1.2 km along the
    # route (s_{N+1} <= stop_by active) is 1.2e-5 m, above feasibility_tol, and every
    # solve that ends on it is refused. SUMO's Bologna network, a red light at
    # s = 1179 m (dd-envelope, 2 s): 652 fallback steps (the car at rest 1.2 m short
    # of the stop in the fail-safe policy, 30 s) -> 0 (with 1e-10 as well). 0: the
    # bounds as they are, wherever the car is on its route (a factor above
    # feasibility_tol / 100 km is refused at load).
    bound_relax_factor: 0
    acceptable_tol: 1e-4
    acceptable_iter: 5
    max_iter: 100
    # Iterative refinement only when the residual asks for it (default: always one
    # extra back-solve): same iteration counts, CPU median per solve N = 180 24.4 ->
    # 21.3 ms, N = 280 31.1 -> 27.2 ms.
    min_refinement_steps: 0
    # (max_cpu_time is not used: with ReOptimizeTNLP Ipopt 3.11 accumulates CPU time
    # over all solves and reports Maximum_CpuTime_Exceeded after ~1 s in total.)
    mu_strategy: monotone
    # Warm start: primal and dual from the previous solution; the barrier starts small
    # and the start is pushed only slightly off the bounds. Iterations per solve
    # (N = 40, accelerating on a straight): 3.5 with the dual warm start vs 7.9
    # without; mu_init 1e-4: 7.4, 1e-8: 4.9; pushes 1e-4: 5.9, 1e-9: 4.6;
    # mu_strategy adaptive: 5.8 (monotone 4.4 in the same comparison).
    mu_init: 1e-6
    warm_start_bound_push: 1e-6
    warm_start_bound_frac: 1e-6
    warm_start_slack_bound_push: 1e-6
    warm_start_slack_bound_frac: 1e-6
    warm_start_mult_bound_push: 1e-6
