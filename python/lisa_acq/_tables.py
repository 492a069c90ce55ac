"""Columns of NumPy arrays, or a pandas DataFrame of them."""

import numpy as np


def table(columns, frame):
    """``columns`` (name -> array or list) as a dict of NumPy arrays, or as a DataFrame when
    ``frame`` is true, or when it is None and pandas is installed."""
    columns = {name: v if isinstance(v, np.ndarray) else np.array(v, dtype=object) for name, v in columns.items()}
    if frame is None:
        try:
            import pandas  # noqa: F401
        except ImportError:
            frame = False
        else:
            frame = True
    if frame:
        import pandas

        return pandas.DataFrame(columns)
    return columns
