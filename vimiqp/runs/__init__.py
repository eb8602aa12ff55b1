"""Runs: a plan into its output folder (``pipeline``), many in worker processes (``batch``),
the paper's experiments (``bench``, ``complexity``) and their Markdown report (``report``)."""
