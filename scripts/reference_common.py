"""What both reference scripts (reference_mlp.py, reference_frols.py) read
and score alike: a `flexarm simulate` CSV and the test part's RRSE, as
`flexarm identify` scores it. Nothing of the project is imported."""
import numpy as np


def read(path, output):
    """The torque and the `output` column of a CSV (`#` lines skipped)."""
    with open(path) as f:
        lines = [l for l in f if not l.startswith("#")]
    header = lines[0].strip().split(",")
    data = np.array([[float(v) for v in l.split(",")] for l in lines[1:]])
    return data[:, header.index("torque")], data[:, header.index(output)]


def rrse(y, p):
    """Root relative squared error of the prediction p of y."""
    return float(np.sqrt(np.sum((y - p) ** 2) / np.sum((y - y.mean()) ** 2)))
