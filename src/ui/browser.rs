//! Thin wrappers over browser services the panels use: the clock, local
//! storage, downloads, the URL and the clipboard. Every failure is returned as
//! a message for the page, never a panic.

use wasm_bindgen::JsCast;

/// Resolves in a later task (a zero-delay timeout), after the browser has
/// had the chance to handle input and paint.
pub async fn next_task() {
    let promise = js_sys::Promise::new(&mut |resolve, _| {
        if let Some(w) = web_sys::window() {
            let _ = w.set_timeout_with_callback(&resolve);
        }
    });
    let _ = wasm_bindgen_futures::JsFuture::from(promise).await;
}

/// Resolves after `ms` milliseconds (a timeout), in a later task.
pub async fn sleep_ms(ms: i32) {
    let promise = js_sys::Promise::new(&mut |resolve, _| {
        if let Some(w) = web_sys::window() {
            let _ = w.set_timeout_with_callback_and_timeout_and_arguments_0(&resolve, ms);
        }
    });
    let _ = wasm_bindgen_futures::JsFuture::from(promise).await;
}

/// Milliseconds from `performance.now()` (0 when unavailable).
pub fn now_ms() -> f64 {
    web_sys::window()
        .and_then(|w| w.performance())
        .map_or(0.0, |p| p.now())
}

fn storage() -> Result<web_sys::Storage, String> {
    web_sys::window()
        .ok_or("no window")?
        .local_storage()
        .map_err(|_| "local storage is not available (private mode?)".to_string())?
        .ok_or_else(|| "local storage is not available".to_string())
}

/// Reads a stored value.
pub fn load(key: &str) -> Option<String> {
    storage().ok()?.get_item(key).ok()?
}

/// Removes a stored value.
pub fn remove(key: &str) -> Result<(), String> {
    storage()?
        .remove_item(key)
        .map_err(|_| "could not change browser storage".to_string())
}

/// Stores a value; a full quota is reported, not swallowed.
pub fn save(key: &str, value: &str) -> Result<(), String> {
    storage()?.set_item(key, value).map_err(|e| {
        let name = e
            .dyn_ref::<js_sys::Error>()
            .map(|e| String::from(e.name()))
            .unwrap_or_default();
        if name.contains("Quota") {
            format!(
                "browser storage is full ({} KB needed): export the session to keep your work",
                value.len() / 1024
            )
        } else {
            format!("could not save to browser storage: {name}")
        }
    })
}

/// Offers `bytes` as a file download named `name`.
pub fn download(name: &str, mime: &str, text: &str) -> Result<(), String> {
    let parts = js_sys::Array::of1(&wasm_bindgen::JsValue::from_str(text));
    let options = web_sys::BlobPropertyBag::new();
    options.set_type(mime);
    let blob = web_sys::Blob::new_with_str_sequence_and_options(&parts, &options)
        .map_err(|_| "could not create the file".to_string())?;
    let url = web_sys::Url::create_object_url_with_blob(&blob)
        .map_err(|_| "could not create the download link".to_string())?;
    let result = click_link(&url, name);
    let _ = web_sys::Url::revoke_object_url(&url);
    result
}

/// Downloads the picture on `canvas` as a PNG file.
pub fn download_canvas_png(canvas: &web_sys::HtmlCanvasElement, name: &str) -> Result<(), String> {
    let url = canvas
        .to_data_url_with_type("image/png")
        .map_err(|_| "could not encode the plot as PNG".to_string())?;
    click_link(&url, name)
}

fn click_link(href: &str, name: &str) -> Result<(), String> {
    let document = web_sys::window()
        .and_then(|w| w.document())
        .ok_or("no document")?;
    let a: web_sys::HtmlAnchorElement = document
        .create_element("a")
        .map_err(|_| "no anchor")?
        .dyn_into()
        .map_err(|_| "no anchor")?;
    a.set_href(href);
    a.set_download(name);
    a.style().set_property("display", "none").ok();
    let body = document.body().ok_or("no body")?;
    body.append_child(&a).map_err(|_| "no body")?;
    a.click();
    let _ = body.remove_child(&a);
    Ok(())
}

/// The page's query string as key/value pairs (percent-decoded).
pub fn query_pairs() -> Vec<(String, String)> {
    let search = web_sys::window()
        .and_then(|w| w.location().search().ok())
        .unwrap_or_default();
    let Ok(params) = web_sys::UrlSearchParams::new_with_str(&search) else {
        return Vec::new();
    };
    let mut out = Vec::new();
    let entries = js_sys::try_iter(&params.entries()).ok().flatten();
    if let Some(entries) = entries {
        for entry in entries.flatten() {
            let pair: js_sys::Array = entry.unchecked_into();
            let k = pair.get(0).as_string().unwrap_or_default();
            let v = pair.get(1).as_string().unwrap_or_default();
            out.push((k, v));
        }
    }
    out
}

/// The page address without its query, e.g. `https://host/app/`.
pub fn base_url() -> String {
    web_sys::window()
        .map(|w| {
            let l = w.location();
            format!(
                "{}{}",
                l.origin().unwrap_or_default(),
                l.pathname().unwrap_or_default()
            )
        })
        .unwrap_or_default()
}

/// Encodes key/value pairs as a query string.
pub fn encode_query(pairs: &[(String, String)]) -> String {
    let Ok(params) = web_sys::UrlSearchParams::new() else {
        return String::new();
    };
    for (k, v) in pairs {
        params.append(k, v);
    }
    String::from(params.to_string())
}

/// Copies text to the clipboard (asynchronously; failures are ignored by the
/// browser's promise, the link stays visible in the page too).
pub fn copy_to_clipboard(text: &str) {
    if let Some(w) = web_sys::window() {
        let _ = w.navigator().clipboard().write_text(text);
    }
}

/// The file chosen in a file input, clearing the input so choosing the same
/// file again fires another change.
pub fn take_file(input: &web_sys::HtmlInputElement) -> Option<web_sys::File> {
    let file = input.files().and_then(|f| f.get(0));
    input.set_value("");
    file
}

/// Reads a chosen file as text, refusing files above `max_bytes`.
pub fn read_file(
    file: web_sys::File,
    max_bytes: f64,
    done: impl FnOnce(Result<String, String>) + 'static,
) {
    if file.size() > max_bytes {
        done(Err(format!(
            "'{}' is {:.1} MB; the limit is {:.0} MB",
            file.name(),
            file.size() / 1e6,
            max_bytes / 1e6
        )));
        return;
    }
    let promise = file.text();
    wasm_bindgen_futures::spawn_local(async move {
        match wasm_bindgen_futures::JsFuture::from(promise).await {
            Ok(v) => done(
                v.as_string()
                    .ok_or_else(|| "the file is not text".to_string()),
            ),
            Err(_) => done(Err("the file could not be read".to_string())),
        }
    });
}
