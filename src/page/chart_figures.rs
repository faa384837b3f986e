//! A chart's text alternative: the figures a sighted reader takes from it,
//! written out for a screen reader (issue 26, "every chart has a text
//! alternative"). The canvas keeps its short accessible name ("Spectrum");
//! these sentences are its accessible description (`aria-describedby`).
//!
//! A line chart is described by its title, the x axis's range, for each
//! line (or point series) its lowest and highest value and where they are,
//! its marked positions (the analytic modes, the data split), its
//! confidence band, and the notes its builder adds for what the lines do
//! not name (a spectrum's peaks, a prediction's fit). A surface is
//! described by its ranges and its extremes with their position and time.
//!
//! Numbers are written to four significant digits (what a reader needs to
//! compare with a table, not every digit); points that are not finite are
//! skipped, as the drawing skips them. Plain text, tested natively; the
//! chart component (`ui::chart`) and the 3D views (`ui::panels::results`)
//! show it.

/// One line or point series of a chart.
pub struct Series<'a> {
    /// Its legend label; empty for a chart of one line (then the y axis's
    /// name says what it is).
    pub label: &'a str,
    pub points: &'a [(f64, f64)],
}

/// What a line chart shows, as its text alternative needs it.
pub struct LineFigures<'a> {
    pub title: &'a str,
    pub x_label: &'a str,
    pub y_label: &'a str,
    pub series: Vec<Series<'a>>,
    /// Marked x positions and their labels.
    pub markers: &'a [(f64, String)],
    /// A ± band drawn around zero (95 % confidence).
    pub band: Option<f64>,
    /// Sentences the chart's builder adds.
    pub notes: &'a [String],
}

/// `v` to four significant digits, without trailing zeros: 0.01234,
/// 3.142, 1235, 1.235e-7.
pub fn number(v: f64) -> String {
    if !v.is_finite() {
        return format!("{v}");
    }
    if v == 0.0 {
        return "0".into();
    }
    let magnitude = v.abs().log10().floor() as i32;
    if !(-4..6).contains(&magnitude) {
        return format!("{v:.3e}");
    }
    let decimals = (3 - magnitude).max(0) as usize;
    let text = format!("{v:.decimals$}");
    if text.contains('.') {
        text.trim_end_matches('0').trim_end_matches('.').to_string()
    } else {
        text
    }
}

/// The lowest and highest finite points of a series (the first of equal ones).
fn extremes(points: &[(f64, f64)]) -> Option<((f64, f64), (f64, f64))> {
    let mut finite = points
        .iter()
        .copied()
        .filter(|(x, y)| x.is_finite() && y.is_finite());
    let first = finite.next()?;
    Some(finite.fold((first, first), |(lo, hi), p| {
        (
            if p.1 < lo.1 { p } else { lo },
            if p.1 > hi.1 { p } else { hi },
        )
    }))
}

/// The text alternative of a line chart (see the module docs).
pub fn describe_lines(f: &LineFigures) -> String {
    let mut out: Vec<String> = (!f.title.trim().is_empty())
        .then(|| sentence(f.title))
        .into_iter()
        .collect();
    let xs = f
        .series
        .iter()
        .flat_map(|s| s.points.iter().map(|p| p.0))
        .filter(|x| x.is_finite());
    let (x0, x1) = xs.fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), x| {
        (a.min(x), b.max(x))
    });
    if x0 > x1 {
        out.push("No data yet.".into());
        return out.join(" ");
    }
    out.push(format!(
        "{} from {} to {}.",
        f.x_label,
        number(x0),
        number(x1)
    ));
    for s in &f.series {
        let Some((lo, hi)) = extremes(s.points) else {
            continue;
        };
        let name = if s.label.trim().is_empty() {
            f.y_label
        } else {
            s.label.trim()
        };
        out.push(format!(
            "{name}: lowest {} at {}, highest {} at {}.",
            number(lo.1),
            number(lo.0),
            number(hi.1),
            number(hi.0)
        ));
    }
    if !f.markers.is_empty() {
        let marks: Vec<String> = f
            .markers
            .iter()
            .map(|(x, label)| format!("{} at {}", label.trim(), number(*x)))
            .collect();
        out.push(format!("Marked: {}.", marks.join(", ")));
    }
    if let Some(b) = f.band {
        out.push(format!("95 % confidence band ±{}.", number(b)));
    }
    out.extend(f.notes.iter().map(|n| sentence(n)));
    out.join(" ")
}

/// The text alternative of a surface z over an x × t grid (row-major
/// `[t][x]`, as `ui::surface::SurfacePlot` draws it).
pub fn describe_surface(title: &str, z_label: &str, x: &[f64], t: &[f64], z: &[f64]) -> String {
    let (nx, nt) = (x.len(), t.len());
    if nx < 2 || nt < 2 || z.len() != nx * nt {
        return format!("{} No data yet.", sentence(title));
    }
    let at = |k: usize| (x[k % nx], t[k / nx]);
    let (mut lo, mut hi) = (None::<usize>, None::<usize>);
    for (k, v) in z.iter().enumerate().filter(|(_, v)| v.is_finite()) {
        if lo.is_none_or(|l| *v < z[l]) {
            lo = Some(k);
        }
        if hi.is_none_or(|h| *v > z[h]) {
            hi = Some(k);
        }
    }
    let mut out = vec![
        sentence(title),
        format!(
            "Position x from {} to {} m, time t from {} to {} s.",
            number(x[0]),
            number(x[nx - 1]),
            number(t[0]),
            number(t[nt - 1])
        ),
    ];
    if let (Some(lo), Some(hi)) = (lo, hi) {
        let ((xl, tl), (xh, th)) = (at(lo), at(hi));
        out.push(format!(
            "{z_label}: lowest {} at x = {} m, t = {} s; highest {} at x = {} m, t = {} s.",
            number(z[lo]),
            number(xl),
            number(tl),
            number(z[hi]),
            number(xh),
            number(th)
        ));
    }
    out.join(" ")
}

/// `text` trimmed, ending with a full stop.
fn sentence(text: &str) -> String {
    let t = text.trim();
    if t.ends_with(['.', '?', '!']) {
        t.to_string()
    } else {
        format!("{t}.")
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn numbers_to_four_significant_digits() {
        let cases = [
            (0.0, "0"),
            (2.71349, "2.713"),
            (-0.012346, "-0.01235"),
            (1234.56, "1235"),
            (20.0, "20"),
            (0.5, "0.5"),
            (123456.0, "123456"),
            (1.23456e-7, "1.235e-7"),
            (2.5e9, "2.500e9"),
        ];
        for (v, text) in cases {
            assert_eq!(number(v), text, "{v}");
        }
        assert_eq!(number(f64::NAN), "NaN");
    }

    /// A spectrum-like chart: two lines, the modes marked, a note. Every
    /// figure a reader needs is in the text, the extremes where they are.
    #[test]
    fn a_line_chart_says_its_ranges_extremes_markers_and_notes() {
        let run: Vec<(f64, f64)> = (0..=100)
            .map(|k| {
                let f = k as f64 * 0.5;
                (f, -((f - 3.25) * (f - 3.25)))
            })
            .collect();
        let reference = [(0.0, 1.0), (10.0, f64::NAN), (50.0, -2.0)];
        let markers = [(3.2, " mode 1".to_string()), (19.9, " mode 2".to_string())];
        let notes = ["Peaks: 3.25 Hz".to_string()];
        let text = describe_lines(&LineFigures {
            title: "Power spectral density",
            x_label: "Frequency (Hz)",
            y_label: "PSD (dB)",
            series: vec![
                Series {
                    label: "this run",
                    points: &run,
                },
                Series {
                    label: "reference",
                    points: &reference,
                },
            ],
            markers: &markers,
            band: None,
            notes: &notes,
        });
        assert_eq!(
            text,
            "Power spectral density. Frequency (Hz) from 0 to 50. \
             this run: lowest -2186 at 50, highest -0.0625 at 3. \
             reference: lowest -2 at 50, highest 1 at 0. \
             Marked: mode 1 at 3.2, mode 2 at 19.9. Peaks: 3.25 Hz."
        );
    }

    #[test]
    fn one_line_is_named_by_its_axis_and_a_band_is_said() {
        let pts = [(0.0, 0.1), (1.0, -0.3), (2.0, 0.2)];
        let text = describe_lines(&LineFigures {
            title: "φee correlation: pass",
            x_label: "Lag",
            y_label: "Normalised correlation",
            series: vec![Series {
                label: "",
                points: &pts,
            }],
            markers: &[],
            band: Some(0.196),
            notes: &[],
        });
        assert_eq!(
            text,
            "φee correlation: pass. Lag from 0 to 2. Normalised correlation: \
             lowest -0.3 at 1, highest 0.2 at 2. 95 % confidence band ±0.196."
        );
    }

    #[test]
    fn an_empty_chart_says_so() {
        let nan = [(f64::NAN, 1.0)];
        let text = describe_lines(&LineFigures {
            title: "Time response",
            x_label: "Time (s)",
            y_label: "y",
            series: vec![Series {
                label: "",
                points: &nan,
            }],
            markers: &[],
            band: None,
            notes: &[],
        });
        assert_eq!(text, "Time response. No data yet.");
        // A chart not drawn yet has no title either.
        let untitled = describe_lines(&LineFigures {
            title: "",
            x_label: "",
            y_label: "",
            series: Vec::new(),
            markers: &[],
            band: None,
            notes: &[],
        });
        assert_eq!(untitled, "No data yet.");
    }

    /// The surface's extremes are found with their position and time
    /// (row-major [t][x]).
    #[test]
    fn a_surface_says_its_ranges_and_where_its_extremes_are() {
        let x = [0.0, 0.5, 1.0];
        let t = [0.0, 0.1];
        let z = [0.0, 0.01, 0.02, -0.005, f64::NAN, 0.03];
        let text = describe_surface("Total displacement y(x, t)", "y (m)", &x, &t, &z);
        assert_eq!(
            text,
            "Total displacement y(x, t). Position x from 0 to 1 m, time t from 0 to 0.1 s. \
             y (m): lowest -0.005 at x = 0 m, t = 0.1 s; highest 0.03 at x = 1 m, t = 0.1 s."
        );
        assert_eq!(
            describe_surface("S", "z", &x, &t, &z[..5]),
            "S. No data yet."
        );
    }
}
