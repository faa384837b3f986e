//! The frame keys of a link (docs/interfaces.md 4.4): what a course page
//! that frames the app chooses besides the settings of 4.2: the sections
//! shown (`sections=`), the fields locked (`lock=`), the origin the page's
//! messages go to (`host-origin=`) and the theme (`theme=`). [`take`]
//! reads them out of a link's pairs, so the rest goes to `page::query`
//! unchanged; every value that names nothing is refused with a sentence
//! naming the key, and the rest of the key's value is kept.

/// The keys this module reads.
pub const KEYS: [&str; 4] = ["sections", "lock", "host-origin", "theme"];

/// What a link's frame keys chose.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Frame {
    /// The section ids shown, in the link's order (`None`: every section).
    pub sections: Option<Vec<String>>,
    /// The Simulation form keys made read-only.
    pub lock: Vec<String>,
    /// The origin messages are posted to (`None`: none is posted).
    pub host_origin: Option<String>,
    /// `theme=projector`.
    pub projector: bool,
}

/// Takes the frame keys out of `pairs`: returns what they chose and the
/// other pairs, in order. `section_ids` are the page's sections,
/// `lockable` says whether a key is a lockable field; every refusal goes
/// to `refused`.
pub fn take(
    pairs: Vec<(String, String)>,
    section_ids: &[&str],
    lockable: impl Fn(&str) -> bool,
    refused: &mut Vec<String>,
) -> (Frame, Vec<(String, String)>) {
    let mut frame = Frame::default();
    let mut rest = Vec::new();
    for (k, v) in pairs {
        match k.as_str() {
            "sections" => {
                let mut shown: Vec<String> = Vec::new();
                for id in list(&v) {
                    if !section_ids.contains(&id.as_str()) {
                        refused.push(format!(
                            "sections: '{id}' is no section (one of {})",
                            section_ids.join(", ")
                        ));
                    } else if !shown.contains(&id) {
                        shown.push(id);
                    }
                }
                frame.sections = (!shown.is_empty()).then_some(shown);
            }
            "lock" => {
                for key in list(&v) {
                    if !lockable(&key) {
                        refused.push(format!("lock: '{key}' is no field of the Simulation form"));
                    } else if !frame.lock.contains(&key) {
                        frame.lock.push(key);
                    }
                }
            }
            "host-origin" => match origin(&v) {
                Some(o) => frame.host_origin = Some(o),
                None => refused.push(format!(
                    "host-origin must be an origin such as https://course.example.org, got '{}'",
                    v.chars().take(80).collect::<String>()
                )),
            },
            "theme" => {
                if v.trim().eq_ignore_ascii_case("projector") {
                    frame.projector = true;
                } else {
                    refused.push(format!(
                        "theme must be one of projector, got '{}'",
                        v.trim()
                    ));
                }
            }
            _ => rest.push((k, v)),
        }
    }
    (frame, rest)
}

/// The items of a comma list, trimmed and lower-cased, empty ones dropped.
fn list(v: &str) -> Vec<String> {
    v.split(',')
        .map(|s| s.trim().to_ascii_lowercase())
        .filter(|s| !s.is_empty())
        .collect()
}

/// `text` as an origin (`scheme://host[:port]`, http or https, nothing
/// after the host but one `/`), lower-cased, if it is one. postMessage's
/// target origin must be exact: a path or a wildcard is refused rather
/// than trimmed, so what the instructor wrote is what is used.
fn origin(text: &str) -> Option<String> {
    let t = text.trim().to_ascii_lowercase();
    let t = t.strip_suffix('/').unwrap_or(&t);
    let rest = t
        .strip_prefix("https://")
        .or_else(|| t.strip_prefix("http://"))?;
    // A port is the digits after the last ':' ("[::1]:8080"); a last ':'
    // inside an IPv6 literal's brackets is no port.
    let (host, port) = match rest.rsplit_once(':') {
        Some((h, p)) if !p.contains(']') => (h, Some(p)),
        _ => (rest, None),
    };
    let host_ok = !host.is_empty()
        && host
            .chars()
            .all(|c| c.is_ascii_alphanumeric() || matches!(c, '.' | '-' | '[' | ']' | ':'));
    let port_ok = port.is_none_or(|p| !p.is_empty() && p.parse::<u16>().is_ok());
    (host_ok && port_ok).then(|| t.to_string())
}

#[cfg(test)]
mod tests {
    use super::*;

    const IDS: [&str; 3] = ["simulation", "results", "nn"];

    fn pairs(list: &[(&str, &str)]) -> Vec<(String, String)> {
        list.iter()
            .map(|(k, v)| (k.to_string(), v.to_string()))
            .collect()
    }

    fn read(list: &[(&str, &str)]) -> (Frame, Vec<(String, String)>, Vec<String>) {
        let mut refused = Vec::new();
        let (f, rest) = take(
            pairs(list),
            &IDS,
            |k| k == "length" || k == "excitation",
            &mut refused,
        );
        (f, rest, refused)
    }

    #[test]
    fn frame_keys_are_taken_and_the_rest_kept_in_order() {
        let (f, rest, refused) = read(&[
            ("length", "0.8"),
            ("sections", "nn, Simulation,nn"),
            ("lock", "length,excitation"),
            ("host-origin", "http://127.0.0.1:8777/"),
            ("theme", "projector"),
            ("tab", "nn"),
        ]);
        assert!(refused.is_empty(), "{refused:?}");
        assert_eq!(f.sections, Some(vec!["nn".into(), "simulation".into()]));
        assert_eq!(f.lock, vec!["length".to_string(), "excitation".into()]);
        assert_eq!(f.host_origin.as_deref(), Some("http://127.0.0.1:8777"));
        assert!(f.projector);
        assert_eq!(rest, pairs(&[("length", "0.8"), ("tab", "nn")]));
    }

    #[test]
    fn what_names_nothing_is_refused_with_its_key() {
        let (f, _, refused) = read(&[
            ("sections", "results,maths"),
            ("lock", "colour,length"),
            ("theme", "neon"),
        ]);
        assert_eq!(f.sections, Some(vec!["results".into()]));
        assert_eq!(f.lock, vec!["length".to_string()]);
        assert_eq!(refused.len(), 3, "{refused:?}");
        assert!(refused[0].starts_with("sections: 'maths'"));
        assert!(refused[1].starts_with("lock: 'colour'"));
        assert!(refused[2].starts_with("theme must be one of projector"));
        let (f, _, refused) = read(&[("sections", "maths")]);
        assert_eq!(f.sections, None, "none known: every section");
        assert_eq!(refused.len(), 1);
    }

    #[test]
    fn only_an_exact_origin_is_a_host_origin() {
        for good in [
            "https://course.example.org",
            "http://localhost:8080",
            "HTTPS://Moodle.Uni.AC.uk/",
        ] {
            assert!(origin(good).is_some(), "{good}");
        }
        for bad in [
            "*",
            "",
            "course.example.org",
            "https://",
            "https://a.org/course",
            "javascript:alert(1)",
            "https://a.org:99999",
            "https://a.org:",
            "ftp://a.org",
            "https://a.org:8o",
        ] {
            assert!(origin(bad).is_none(), "{bad}");
            let (f, _, refused) = read(&[("host-origin", bad)]);
            assert_eq!(f.host_origin, None);
            assert!(refused[0].starts_with("host-origin must be an origin"));
        }
    }
}
