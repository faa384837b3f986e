//! The frame keys of a link (docs/interfaces.md 4.4): what a course page
//! that frames the app chooses besides the settings of 4.2: the sections
//! shown (`sections=`), the fields locked (`lock=`), the origin the page's
//! messages go to (`host-origin=`) and the theme (`theme=`). [`take`]
//! reads them out of a link's pairs, so the rest goes to `page::query`
//! unchanged; every value that names nothing is refused with a sentence
//! naming the key, and the rest of the key's value is kept. [`Frame::pairs`]
//! writes them back (the "Embed this" dialog), so what `take` reads from
//! them is the frame written.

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
    /// `theme=`: `None` follows the browser's colour scheme.
    pub theme: Option<Theme>,
}

/// A theme a link forces (`theme=`).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Theme {
    /// Large type, high contrast, thick chart lines, on a light ground.
    Projector,
    /// Light ink on a dark ground, whatever the browser prefers.
    Dark,
    /// Dark ink on a light ground, whatever the browser prefers.
    Light,
}

impl Theme {
    pub const ALL: [Theme; 3] = [Theme::Projector, Theme::Dark, Theme::Light];

    /// The value in a link.
    pub fn key(self) -> &'static str {
        match self {
            Theme::Projector => "projector",
            Theme::Dark => "dark",
            Theme::Light => "light",
        }
    }
}

impl Frame {
    /// The frame keys that give this frame, in the order of [`KEYS`]
    /// (nothing for what is the default: every section, no lock, no host,
    /// the browser's theme).
    pub fn pairs(&self) -> Vec<(String, String)> {
        let mut out = Vec::new();
        if let Some(ids) = &self.sections {
            out.push(("sections".into(), ids.join(",")));
        }
        if !self.lock.is_empty() {
            out.push(("lock".into(), self.lock.join(",")));
        }
        if let Some(o) = &self.host_origin {
            out.push(("host-origin".into(), o.clone()));
        }
        if let Some(t) = self.theme {
            out.push(("theme".into(), t.key().into()));
        }
        out
    }
}

/// The most a frame's height may be, CSS px (the "Embed this" dialog).
pub const MAX_HEIGHT: u32 = 4000;
/// The least.
pub const MIN_HEIGHT: u32 = 200;

/// The pairs of an embedding link ("Embed this"): `embed=1`, the frame's
/// keys, the section it opens on (`tab`, left out when it is the first
/// shown, which opens anyway) and the page's `settings` (what "Copy link"
/// writes), in that order.
pub fn embed_pairs(
    frame: &Frame,
    tab: &str,
    first_section: &str,
    settings: Vec<(String, String)>,
) -> Vec<(String, String)> {
    let mut out = vec![("embed".to_string(), "1".to_string())];
    let mut keys = frame.pairs().into_iter();
    // sections first, then tab beside it, then the rest of the frame.
    if frame.sections.is_some() {
        out.extend(keys.next());
    }
    if tab != first_section {
        out.push(("tab".into(), tab.into()));
    }
    out.extend(keys);
    out.extend(settings);
    out
}

/// The HTML a course page pastes: an `<iframe>` of `url` with `title`, a
/// starting `height` (CSS px) and full screen allowed; with `app_origin`
/// (when the link names a host origin, so the frame posts its height) the
/// few lines of script that resize the frame as its content changes.
pub fn iframe_snippet(url: &str, title: &str, height: u32, app_origin: Option<&str>) -> String {
    let mut html = format!(
        "<iframe id=\"flexarm\" src=\"{}\" title=\"{}\" allowfullscreen\n  style=\"width:100%;height:{height}px;border:0\"></iframe>",
        html_escaped(url),
        html_escaped(title)
    );
    if let Some(origin) = app_origin {
        html.push_str(&format!(
            "\n<script>\n  addEventListener(\"message\", (e) => {{\n    if (e.origin !== \"{}\") return;\n    const m = typeof e.data === \"string\" ? JSON.parse(e.data) : e.data;\n    if (m.type === \"flexarm:resize\") document.getElementById(\"flexarm\").style.height = m.height + \"px\";\n  }});\n</script>",
            origin.replace(['"', '\\', '<'], "")
        ));
    }
    html
}

/// `text` escaped for HTML text or a double-quoted attribute.
pub fn html_escaped(text: &str) -> String {
    let mut out = String::with_capacity(text.len());
    for c in text.chars() {
        match c {
            '&' => out.push_str("&amp;"),
            '"' => out.push_str("&quot;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            c => out.push(c),
        }
    }
    out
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
            "host-origin" => match host_origin(&v) {
                Ok(o) => frame.host_origin = Some(o),
                Err(e) => refused.push(e),
            },
            "theme" => {
                let v = v.trim();
                match Theme::ALL
                    .into_iter()
                    .find(|t| v.eq_ignore_ascii_case(t.key()))
                {
                    Some(t) => frame.theme = Some(t),
                    None => refused.push(format!(
                        "theme must be one of {}, got '{}'",
                        Theme::ALL.map(Theme::key).join(", "),
                        v.chars().take(40).collect::<String>()
                    )),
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

/// `text` as an origin, or the sentence refusing it (the "Embed this"
/// dialog's field says what the link would).
pub fn host_origin(text: &str) -> Result<String, String> {
    origin(text).ok_or_else(|| {
        format!(
            "host-origin must be an origin such as https://course.example.org, got '{}'",
            text.chars().take(80).collect::<String>()
        )
    })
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
        assert_eq!(f.theme, Some(Theme::Projector));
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
        assert!(
            refused[2].starts_with("theme must be one of projector, dark, light, got 'neon'"),
            "{}",
            refused[2]
        );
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

    #[test]
    fn a_frame_written_reads_back_as_itself() {
        let frame = Frame {
            sections: Some(vec!["nn".into(), "simulation".into()]),
            lock: vec!["length".into(), "excitation".into()],
            host_origin: Some("https://course.example.org".into()),
            theme: Some(Theme::Dark),
        };
        let (read_back, rest, refused) = {
            let mut refused = Vec::new();
            let (f, rest) = take(
                frame.pairs(),
                &IDS,
                |k| k == "length" || k == "excitation",
                &mut refused,
            );
            (f, rest, refused)
        };
        assert!(
            refused.is_empty() && rest.is_empty(),
            "{refused:?} {rest:?}"
        );
        assert_eq!(read_back, frame);
        assert!(
            Frame::default().pairs().is_empty(),
            "the default frame needs no key"
        );
        for t in Theme::ALL {
            let (f, _, refused) = read(&[("theme", &t.key().to_uppercase())]);
            assert!(refused.is_empty());
            assert_eq!(f.theme, Some(t));
        }
    }

    #[test]
    fn an_embedding_link_reads_back_as_its_frame_tab_and_settings() {
        let frame = Frame {
            sections: Some(vec!["results".into(), "simulation".into()]),
            lock: vec!["length".into()],
            host_origin: None,
            theme: Some(Theme::Projector),
        };
        let settings = pairs(&[("length", "0.8")]);
        let written = embed_pairs(&frame, "simulation", "results", settings.clone());
        let keys: Vec<&str> = written.iter().map(|(k, _)| k.as_str()).collect();
        assert_eq!(
            keys,
            ["embed", "sections", "tab", "lock", "theme", "length"]
        );
        let mut refused = Vec::new();
        let (read_back, rest) = take(written, &IDS, |k| k == "length", &mut refused);
        assert!(refused.is_empty(), "{refused:?}");
        assert_eq!(read_back, frame);
        assert_eq!(
            rest,
            pairs(&[("embed", "1"), ("tab", "simulation"), ("length", "0.8")])
        );
        // The first section opens anyway: no tab key.
        let written = embed_pairs(&Frame::default(), "simulation", "simulation", Vec::new());
        assert_eq!(written, pairs(&[("embed", "1")]));
    }

    #[test]
    fn the_iframe_snippet_escapes_its_attributes() {
        let html = iframe_snippet(
            "https://a.org/?embed=1&lock=length",
            "Ex \"1\" <arm>",
            800,
            None,
        );
        assert_eq!(
            html,
            "<iframe id=\"flexarm\" src=\"https://a.org/?embed=1&amp;lock=length\" title=\"Ex &quot;1&quot; &lt;arm&gt;\" allowfullscreen\n  style=\"width:100%;height:800px;border:0\"></iframe>"
        );
        let html = iframe_snippet("https://a.org/", "Ex", 700, Some("https://a.org"));
        assert!(
            html.contains("<script>") && html.contains("e.origin !== \"https://a.org\""),
            "{html}"
        );
    }
}
