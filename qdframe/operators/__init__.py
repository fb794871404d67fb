"""Operators of the unifying framework (Cully & Demiris 2018): who is picked, by what score, and
how offspring are made.

- :mod:`~qdframe.operators.selectors`: parents from a container [uniform, score_proportionate,
  tournament, pareto, from_population, random].
- :mod:`~qdframe.operators.scores`: what a selector ranks by [fitness, novelty,
  local_competition, curiosity].
- :mod:`~qdframe.operators.variation`: offspring from parents [polynomial, gaussian, iso_line, sbx].
"""
