"""Small example data shipped with auglab (regenerate with ``python -m auglab.data.make_examples``)."""
