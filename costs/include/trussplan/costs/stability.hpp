// The stability cost of docs/model.md section 7: how far the partly built truss sags under its
// own weight.
//
// Model: a linear pin-jointed truss, three displacement degrees of
// freedom per node, each installed strut a bar of axial stiffness EA/L along its direction. The
// nodes of the first piece (clamped to the fixture) are fixed; every other node touched by an
// installed strut is free. The load is self-weight in -z: each strut's weight split half to each
// end node, plus one node mass on each node the installed struts touch. The cost is the largest
// Euclidean displacement of a free node. A structure that cannot carry the load in equilibrium
// (a mechanism: a stiffness matrix that is singular, such as a node held by one strut, or a part
// not connected to the fixed nodes through struts) has no deflection and is reported as such.
//
// The solver lives behind CostEvaluator::stability (cost_model.hpp); CHOLMOD stays in the sources.
#pragma once

namespace trussplan {

struct StabilityResult {
  /// True when the installed struts do not hold the free nodes (singular stiffness matrix).
  bool mechanism = false;
  /// Largest displacement of a free node, metres; meaningless (0) when `mechanism`.
  double max_deflection = 0.0;
  /// Number of unconstrained degrees of freedom solved for (3 per free node touched by a strut).
  int free_dofs = 0;

  /// The stability cost: the deflection, or +infinity for a mechanism (a state a plan may still
  /// pass through, at an infinite cost when stability is weighed: docs/plan-format.md,
  /// Mechanisms).
  double cost() const;
};

}  // namespace trussplan
