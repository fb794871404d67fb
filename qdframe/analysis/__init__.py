"""Reading results: runs compared in groups, and the report.

- :mod:`~qdframe.analysis.groups`: runs grouped by arm, with intervals and rank tests.
- :mod:`~qdframe.analysis.report`: report.html and its figures.
- :mod:`~qdframe.analysis.compare`: the ``compare`` pipeline stage.
"""
