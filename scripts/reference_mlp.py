"""A textbook NARX MLP as a reference for the README's friction table:
one hidden layer of tanh units, trained by SciPy's Levenberg-Marquardt
(scipy.optimize.least_squares, method="lm", MINPACK) on the one-step error
of the first 70 % of the estimation half, the best of a few seeded random
starts by the free run over its last 30 %, scored as `flexarm identify`
scores every model: one free run from the first sample (seeded with the
first k measured outputs) over the whole record, its RRSE over the test
half; beside the least-squares ARX of the same lags (with a constant).

    python3 -m venv /tmp/sip && /tmp/sip/bin/pip install numpy scipy
    flexarm simulate --preset sheffield-friction --out friction.csv
    /tmp/sip/bin/python scripts/reference_mlp.py friction.csv end_acceleration 10

Arguments: the CSV, the output column, ny = nu (delay 1), and optionally the
hidden units (default 5) and the number of starts (default 3). Nothing of
the project is imported: this is the independent figure.
"""
import sys

import numpy as np
from scipy.optimize import least_squares

from reference_common import read, rrse


def regressors(u, y, k, rows):
    """[y(t-1) .. y(t-k), u(t-1) .. u(t-k)] for t in rows."""
    return np.array([np.concatenate([y[t - k:t][::-1], u[t - k:t][::-1]]) for t in rows])


def free_run(predict, u, y, k, start, end):
    """Free run of the model over start..end, seeded with the measured
    outputs before start."""
    yy = y.copy()
    for t in range(start, end):
        x = np.concatenate([yy[t - k:t][::-1], u[t - k:t][::-1]])
        yy[t] = predict(x)
        if not np.isfinite(yy[t]) or abs(yy[t]) > 1e6 * (np.abs(y).max() + 1):
            yy[t:end] = np.nan
            break
    return yy[start:end]


def main():
    path, output, k = sys.argv[1], sys.argv[2], int(sys.argv[3])
    hidden = int(sys.argv[4]) if len(sys.argv) > 4 else 5
    starts = int(sys.argv[5]) if len(sys.argv) > 5 else 3
    max_nfev = int(sys.argv[6]) if len(sys.argv) > 6 else 200
    u, y = read(path, output)
    n = len(y)
    split = round(0.5 * n)
    val = k + round(0.7 * (split - k))
    # Normalise by the estimation half's mean and deviation.
    mu, su = u[:split].mean(), u[:split].std() or 1.0
    my, sy = y[:split].mean(), y[:split].std() or 1.0
    un, yn = (u - mu) / su, (y - my) / sy

    # Least-squares ARX (with a constant) on the estimation half.
    x = regressors(un, yn, k, range(k, split))
    a = np.hstack([x, np.ones((len(x), 1))])
    theta, *_ = np.linalg.lstsq(a, yn[k:split], rcond=None)
    ls = free_run(lambda r: r @ theta[:-1] + theta[-1], un, yn, k, k, n)
    ls_rrse = rrse(yn[split:], ls[split - k:])

    width = 2 * k
    size = hidden * (width + 1) + hidden + 1

    def unpack(w):
        w1 = w[: hidden * width].reshape(hidden, width)
        b1 = w[hidden * width: hidden * (width + 1)]
        w2 = w[hidden * (width + 1): hidden * (width + 1) + hidden]
        return w1, b1, w2, w[-1]

    def net(w, r):
        w1, b1, w2, b2 = unpack(w)
        return np.tanh(r @ w1.T + b1) @ w2 + b2

    def jac(w, r):
        """d net / d w for each row of r, analytic (MINPACK's finite
        differences cost one network pass per weight per iteration)."""
        w1, b1, w2, _ = unpack(w)
        h = np.tanh(r @ w1.T + b1)
        dh = (1.0 - h * h) * w2
        return np.hstack([(dh[:, :, None] * r[:, None, :]).reshape(len(r), -1), dh, h,
                          np.ones((len(r), 1))])

    xt = regressors(un, yn, k, range(k, val))
    best = None
    for s in range(starts):
        rng = np.random.default_rng(s + 1)
        w0 = rng.normal(0.0, 1.0 / np.sqrt(width), size)
        fit = least_squares(lambda w: net(w, xt) - yn[k:val], w0, jac=lambda w: jac(w, xt),
                            method="lm", max_nfev=max_nfev)
        vrun = free_run(lambda r: net(fit.x, r[None, :])[0], un, yn, k, k, split)[val - k:]
        score = rrse(yn[val:split], vrun) if np.all(np.isfinite(vrun)) else np.inf
        print(f"start {s + 1}: one-step cost {fit.cost:.4e}, validation free-run RRSE {score:.4g}", file=sys.stderr)
        if best is None or score < best[0]:
            best = (score, fit.x)
    run = free_run(lambda r: net(best[1], r[None, :])[0], un, yn, k, k, n)[split - k:]
    mlp_rrse = rrse(yn[split:], run) if np.all(np.isfinite(run)) else float("inf")
    print(f"{output} ny=nu={k}: LS ARX test free-run RRSE {ls_rrse:.4g}; "
          f"SciPy LM MLP {hidden} tanh ({starts} starts) {mlp_rrse:.4g} ({mlp_rrse / ls_rrse:.2f}x LS)")


if __name__ == "__main__":
    main()
