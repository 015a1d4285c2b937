"""The parts of tools/figures, the entry point (its docstring is the tool's --help):

- cases: what each figure runs (CASES), the files it reads (INPUTS), its page and product;
- running: `run`, one case's command into its folder with run.json beside it;
- reading: a case's folder as `write` reads it (Run), and the provenance table every
  block starts with;
- one module per page's blocks: controller (fleet, leader-stress, falsify,
  falsify-summary), networks (networks-*), nndk (nndk-model, nn-certify), startup.

Standard library only; imported with tools/ on sys.path, as tools/docblock.py is.
"""
