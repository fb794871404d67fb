"""The DLLM reproduction study: runs of this plugin against the thesis's own figures.

- :mod:`~qdframe_hexapod.study.thesis`: the thesis's figures, as published.
- :mod:`~qdframe_hexapod.study.verdicts`: each chapter-4 claim against the runs (agrees / differs).
- :mod:`~qdframe_hexapod.study.report`: the ``dllm_report`` pipeline stage (report.html).
- :mod:`~qdframe_hexapod.study.layer1`: figure 4.2 from a layer-1 run (``qdframe layer1-study``).
- :mod:`~qdframe_hexapod.study.versatility`: figure 4.3, the layer-1 repertoires' versatility.
"""
