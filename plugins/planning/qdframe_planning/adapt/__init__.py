"""Adapting to the robot as it is: the swing-height adaptations (:mod:`~qdframe_planning.adapt.adaptations`),
GP-UCB Bayesian optimisation (:mod:`~qdframe_planning.adapt.bo`) and M-BOA's model of a damaged
robot over its repertoire (:mod:`~qdframe_planning.adapt.mboa`)."""
