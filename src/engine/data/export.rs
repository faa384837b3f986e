//! CSV out ([`DataSet::to_csv`]): `t,<names…>` then one row per sample,
//! `t = k·sample_period`, `,` separated, `.` decimal point, `\n` line ends.
//! Numbers are printed in the shortest form that parses back to the same
//! bits (plain `{}` notation, or `{:e}` for magnitudes below 1e-5 or from
//! 1e16 on), so export → import is exact. Prepared data
//! ([`DataSet::prepared`]) open with the line `# prepared: RECIPE`, which the
//! importer reads back.

use std::fmt;

use super::DataSet;

/// Writes `v` so that `str::parse::<f64>` gives back the same bits.
fn push_f64(out: &mut String, v: f64) {
    use fmt::Write;
    let a = v.abs();
    // Both forms are Rust's shortest round-trip digits; `{}` alone would
    // spell 1e-300 with 300 zeros.
    let _ = if v != 0.0 && a.is_finite() && !(1e-5..1e16).contains(&a) {
        write!(out, "{v:e}")
    } else {
        write!(out, "{v}")
    };
}

/// Writes a header field, quoted (RFC 4180) when the CSV syntax needs it.
fn push_name(out: &mut String, name: &str) {
    if name.contains([',', '"', '\n', '\r']) || name.trim() != name {
        out.push('"');
        out.push_str(&name.replace('"', "\"\""));
        out.push('"');
    } else {
        out.push_str(name);
    }
}

impl DataSet {
    /// The data set as CSV text (module docs for the format). Columns beyond
    /// the shorter of `names`/`columns`, and rows beyond the shortest
    /// column, are not written. Non-finite values are written as `NaN`/`inf`
    /// (which the importer refuses).
    pub fn to_csv(&self) -> String {
        let cols = self.names.len().min(self.columns.len());
        let rows = self.columns[..cols].iter().map(Vec::len).min().unwrap_or(0);
        let mut out = String::with_capacity((rows + 1) * (cols + 1) * 22);
        if !self.prepared.is_empty() {
            out.push_str(super::PREPARED_COMMENT);
            out.push_str(&self.prepared);
            out.push('\n');
        }
        out.push('t');
        for name in &self.names[..cols] {
            out.push(',');
            push_name(&mut out, name);
        }
        out.push('\n');
        for k in 0..rows {
            push_f64(&mut out, self.time(k));
            for c in &self.columns[..cols] {
                out.push(',');
                push_f64(&mut out, c[k]);
            }
            out.push('\n');
        }
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn numbers_print_in_round_trip_form() {
        for v in [
            0.0,
            -0.0,
            1.0,
            -2.5,
            0.1,
            1.0 / 3.0,
            1e-5,
            9.99e-6,
            1e16,
            123456789.125,
            f64::MIN_POSITIVE,
            5e-324,
            f64::MAX,
            -f64::MAX,
        ] {
            let mut s = String::new();
            push_f64(&mut s, v);
            assert_eq!(
                s.parse::<f64>().unwrap().to_bits(),
                v.to_bits(),
                "{v} as {s}"
            );
            assert!(s.len() <= 24, "{v} printed as {s}");
        }
        let mut s = String::new();
        push_f64(&mut s, 0.001);
        assert_eq!(s, "0.001");
    }

    #[test]
    fn export_writes_contract_header_and_times() {
        let d = DataSet {
            names: vec!["torque".into(), "hub_angle".into()],
            columns: vec![vec![1.0, -2.0, 0.5], vec![0.0, 1e-7, 3.0]],
            sample_period: 0.25,
            source: String::new(),
            name: String::new(),
            prepared: String::new(),
        };
        assert_eq!(
            d.to_csv(),
            "t,torque,hub_angle\n0,1,0\n0.25,-2,1e-7\n0.5,0.5,3\n"
        );
        // Ragged columns write only the common rows.
        let mut r = d.clone();
        r.columns[1].pop();
        assert_eq!(r.to_csv().lines().count(), 3);
        let empty = DataSet {
            names: vec![],
            columns: vec![],
            sample_period: 1.0,
            source: String::new(),
            name: String::new(),
            prepared: String::new(),
        };
        assert_eq!(empty.to_csv(), "t\n");
    }
}
