"""Comparison of rockdem runs with Matsuda & Iwase (2002): reading run folders (runio),
the computations (analysis) and the figures (figures)."""
