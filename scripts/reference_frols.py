"""SysIdentPy's FROLS (the textbook polynomial NARX) on a `flexarm simulate`
run, as the reference beside `flexarm identify --method frols` in the
README's friction table: degree 2, ylag = xlag = k, the number of terms by
AIC over the first 20, fitted on the first half, scored as `flexarm
identify` scores every model: one free run from the first sample (seeded
with the first k measured outputs) over the whole record, its RRSE over the
second half; beside the least-squares ARX of the same lags (numpy, no
constant).

    python3 -m venv /tmp/sip && /tmp/sip/bin/pip install sysidentpy==0.9.0
    flexarm simulate --preset sheffield-friction --out friction.csv
    /tmp/sip/bin/python scripts/reference_frols.py friction.csv end_acceleration 10

Arguments: the CSV, the output column, k (delay 1), and optionally the
degree (default 2) and the criterion (aic, bic, fpe; default aic).
"""
import sys

import numpy as np
from sysidentpy.basis_function import Polynomial
from sysidentpy.model_structure_selection import FROLS
from sysidentpy.parameter_estimation import LeastSquares

from reference_common import read, rrse


def main():
    path, output, k = sys.argv[1], sys.argv[2], int(sys.argv[3])
    degree = int(sys.argv[4]) if len(sys.argv) > 4 else 2
    criterion = sys.argv[5] if len(sys.argv) > 5 else "aic"
    u, y = read(path, output)
    split = round(0.5 * len(y))
    model = FROLS(ylag=k, xlag=k, basis_function=Polynomial(degree=degree),
                  estimator=LeastSquares(), order_selection=True,
                  info_criteria=criterion, n_info_values=20)
    model.fit(X=u[:split].reshape(-1, 1), y=y[:split].reshape(-1, 1))
    # One free run from the start (SysIdentPy predicts from the first
    # max_lag measured values on).
    p = model.predict(X=u.reshape(-1, 1), y=y.reshape(-1, 1)).ravel()[split:]
    frols = rrse(y[split:], p) if np.all(np.isfinite(p)) else float("inf")

    # Least-squares ARX of the same lags, free run from the split.
    rows = range(k, split)
    a = np.array([np.concatenate([y[t - k:t][::-1], u[t - k:t][::-1]]) for t in rows])
    theta, *_ = np.linalg.lstsq(a, y[k:split], rcond=None)
    yy = y.copy()
    for t in range(k, len(y)):
        yy[t] = np.concatenate([yy[t - k:t][::-1], u[t - k:t][::-1]]) @ theta
    ls = rrse(y[split:], yy[split:])
    print(f"{output} ny=nu={k}: LS ARX test free-run RRSE {ls:.4g}; SysIdentPy FROLS degree "
          f"{degree}, {criterion} ({len(model.final_model)} terms) {frols:.4g} ({frols / ls:.2f}x LS)")


if __name__ == "__main__":
    main()
