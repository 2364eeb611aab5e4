//! The decision cycle: phases, preferences, decide, impasses and the goal stack, support, RHS actions.
