"""Latent Space Roadmap (Paper B): visual action planning in a learned latent space.

The package is split along the paper's three modules. The *mapping module* (``models``,
``losses``, ``train``, ``data``) turns images into latent encodings ``z``. Everything else works
on encodings as plain numpy arrays and never needs a network:

- ``roadmap`` builds the roadmap from encoded pairs (Algorithm 2): reference graph, UPGMA
  clustering cut at a threshold τ, one node per cluster, edges from the action pairs.
- ``tau`` chooses τ (Algorithm 3): the most roadmap edges within a bound on the number of
  weakly connected components.
- ``planner`` finds all shortest node paths between a start and a goal encoding and executes
  them with re-planning after every action.
- ``apn`` is the Action Proposal Network, an MLP from consecutive latent states to an action.
- ``evaluation`` scores a roadmap against ground-truth states (% all, % any, % trans,
  clustering scores, edge correctness, covered-region recognition).
- ``stacking`` is the box-stacking validation task with known ground truth.

Submodules are imported explicitly; this package imports nothing so that ``import clothlab``
stays cheap.
"""
