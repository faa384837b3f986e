//! The Results section (the seed's Results GUI): any signal in time and
//! frequency, peak and statistics tables, overlay of a reference run, the 3D
//! motion y(x, t), the animated top view, and CSV export and import.

use std::sync::Arc;

use leptos::prelude::*;

use crate::engine::core::decimal::parse_f64;
use crate::engine::data::{DataSet, ImportOptions, signal_label};
use crate::engine::ident::settings::{DATA_FIELDS, field};
use crate::engine::signal::peaks::{MODE_MATCH_REL, matching_mode};
use crate::engine::signal::spectrum::{Scale, power_db};
use crate::engine::signal::stats::stats;
use crate::engine::sim::simulate::Simulation;
use crate::page::chart_figures::describe_surface;
use crate::page::chart_size::ChartSize;
use crate::page::surface_mesh;
use crate::page::view as rows;
use crate::page::view::ColourMap;
use crate::ui::browser;
use crate::ui::chart::{Chart, description_id, width_changes};
use crate::ui::components::analysis::AnalysisCharts;
use crate::ui::components::charts::{period_text, spectrum_plot, time_plot};
use crate::ui::components::fields::{kept_choice, kept_text};
use crate::ui::components::file_import::{FileImport, Imported};
use crate::ui::plot::{self, LinePlot};
use crate::ui::scheduler;
use crate::ui::state::AppState;
use crate::ui::surface::{self, SurfacePlot};

#[component]
pub fn ResultsPanel() -> impl IntoView {
    let state = expect_context::<AppState>();
    let signal_name = kept_choice::<String>(state, &rows::SIGNAL);
    let scale = kept_choice::<Scale>(state, &rows::SCALE);
    let import_period = RwSignal::new(String::new());
    let import_message = RwSignal::new(None::<(bool, String)>);

    let names = Memo::new(move |_| {
        state
            .data
            .with(|d| d.as_ref().map(|d| d.names.clone()).unwrap_or_default())
    });
    // Keep the chosen signal valid for the current data.
    Effect::new(move |_| {
        let n = names.get();
        if !n.is_empty() && !n.contains(&signal_name.get_untracked()) {
            signal_name.set(n.get(1).or(n.first()).cloned().unwrap_or_default());
        }
    });
    let modes = move || {
        if state.data_imported.get() {
            Vec::new()
        } else {
            state
                .simulation
                .with(|s| s.as_ref().map(|s| s.modes_hz.clone()).unwrap_or_default())
        }
    };
    let time = Signal::derive(move || {
        let data = state.data.get()?;
        let r = state.reference.get();
        Some(time_plot(
            &data,
            &signal_name.get(),
            r.as_ref().map(|r| &r.data),
            &modes(),
        ))
    });
    let spectrum = Memo::new(move |_| {
        let data = state.data.get()?;
        let r = state.reference.get();
        Some(spectrum_plot(
            &data,
            &signal_name.get(),
            r.as_ref().map(|r| &r.data),
            scale.get(),
            &modes(),
        ))
    });
    let spectrum_plot_sig = Signal::derive(move || spectrum.get().map(|s| s.0));
    let peaks = move || spectrum.get().map(|s| s.1).unwrap_or_default();

    let export_csv = move |_| {
        let Some(data) = state.data.get() else {
            state.error("Nothing to export yet: simulate or import data first.");
            return;
        };
        if let Err(e) = browser::download("flexarm-run.csv", "text/csv", &data.to_csv()) {
            state.error(e);
        }
    };
    let on_import = Callback::new(move |(name, text): Imported| {
        // Empty: the file's `t` column gives it (nothing is guessed).
        let period_text = import_period.get_untracked();
        let period = if period_text.trim().is_empty() {
            None
        } else {
            match field(DATA_FIELDS, "sample-period").parse(&period_text) {
                Ok(p) => Some(p),
                Err(e) => {
                    import_message.set(Some((true, format!("Not imported: {e}"))));
                    return;
                }
            }
        };
        let opts = ImportOptions {
            sample_period: period,
            ..ImportOptions::default()
        };
        let result = text.and_then(|t| DataSet::from_csv(&t, &opts).map_err(|e| e.to_string()));
        match result {
            Ok(mut data) => {
                data.source = format!("imported from {name}");
                data.name = name.clone();
                let msg = format!(
                    "Imported {} rows × {} columns from {name} (sample period {} s).",
                    data.len(),
                    data.names.len(),
                    data.sample_period
                );
                state.data.set(Some(Arc::new(data)));
                state.data_imported.set(true);
                state.reference.set(None);
                import_message.set(Some((false, msg)));
            }
            Err(e) => import_message.set(Some((true, format!("Not imported: {name}: {e}")))),
        }
    });

    view! {
        <section class="panel wide" aria-label="Results">
            <div class="card">
                <div class="actions">
                    <label for="results-signal">"Signal"</label>
                    <select id="results-signal" on:change=move |ev| signal_name.set(event_target_value(&ev))>
                        {move || names.get().into_iter().map(|n| {
                            let sel = n == signal_name.get();
                            view! { <option value=n.clone() selected=sel>{signal_label(&n)}</option> }
                        }).collect_view()}
                    </select>
                    <label for="results-scale">"Spectrum scale"</label>
                    <select id="results-scale" on:change=move |ev| scale.set(if event_target_value(&ev) == "linear" { Scale::Linear } else { Scale::Decibel })>
                        <option value="db" selected=move || scale.get() == Scale::Decibel>{Scale::Decibel.label()}</option>
                        <option value="linear" selected=move || scale.get() == Scale::Linear>{Scale::Linear.label()}</option>
                    </select>
                    <button on:click=move |_| state.reference.set(state.simulation.get()) disabled=move || state.simulation.with(|s| s.is_none()) || state.data_imported.get()
                        title="Keep this run to overlay it on the next one (say payload 0 against 0.05)">"Keep as reference"</button>
                    <button on:click=move |_| state.reference.set(None) disabled=move || state.reference.with(|r| r.is_none())>"Clear reference"</button>
                    <span class="spacer"></span>
                    <button on:click=export_csv disabled=move || state.data.with(|d| d.is_none())>"Export CSV"</button>
                    <FileImport label="Import data" input_label="Data file" accept=".csv,.dat,.txt,.asc,text/csv,text/plain"
                        max_bytes=ImportOptions::default().max_bytes as f64 on_import=on_import/>
                    <label for="import-period">"Import sample period (s)"</label>
                    <input id="import-period" type="text" class="w10" placeholder="from t; needed if no header" prop:value=move || import_period.get()
                        on:input=move |ev| import_period.set(event_target_value(&ev))/>
                </div>
                {move || import_message.get().map(|(err, m)| view! { <p role="alert" class:error-text=err>{m}</p> })}
                <p class="muted">{move || state.data.with(|d| d.as_ref().map_or_else(
                    || "No data yet: run a simulation (Simulation tab) or import a measured file.".to_string(),
                    |d| format!("Data: {} · {} samples at {} s", d.source, d.len(), period_text(d.sample_period))))}
                    {move || state.reference.with(|r| r.as_ref().map(|r| format!(" · reference: {}", r.data.source)))}
                </p>
            </div>
            <div class="grid2">
                <div class="card">
                    <Chart label="Time response" plot=time file="time-response"/>
                    <StatsTable signal_name=signal_name/>
                </div>
                <div class="card">
                    <Chart label="Spectrum" plot=spectrum_plot_sig file="spectrum"/>
                    <table class="data" aria-label="Spectral peaks">
                        <thead><tr><th>"Peak"</th><th>"Frequency (Hz)"</th><th>"Level (dB)"</th><th>"Analytic mode (Hz)"</th></tr></thead>
                        <tbody>
                            {move || {
                                let m = modes();
                                let bin = spectrum.with(|s| s.as_ref().map_or(0.0, |s| s.2));
                                peaks().into_iter().enumerate().map(|(i, p)| {
                                    let mode = if m.is_empty() {
                                        "–".to_string()
                                    } else {
                                        matching_mode(p.freq, &m, bin).map_or_else(|| "no mode near".into(), |f| format!("{f:.2}"))
                                    };
                                    view! { <tr><td>{i + 1}</td><td>{format!("{:.2}", p.freq)}</td>
                                        <td>{format!("{:.1}", power_db(p.level))}</td>
                                        <td>{mode}</td></tr> }
                                }).collect_view()
                            }}
                        </tbody>
                    </table>
                    <p class="muted">{format!("A peak shows an analytic mode when within {:.0} % of it (or two frequency bins); otherwise \"no mode near\".", 100.0 * MODE_MATCH_REL)}</p>
                </div>
            </div>
            <AnalysisCharts signal_name=signal_name modes=Signal::derive(modes)/>
            <div class="grid2">
                <div class="card"><Motion3d/></div>
                <div class="card"><ArmAnimation/></div>
            </div>
        </section>
    }
}

#[component]
fn StatsTable(signal_name: RwSignal<String>) -> impl IntoView {
    let state = expect_context::<AppState>();
    let row = move |data: Option<Arc<DataSet>>, label: &'static str| {
        let data = data?;
        let col = data.column(&signal_name.get())?;
        let s = stats(col);
        Some(
            view! { <tr><td>{label}</td><td>{plot::tick(s.mean)}</td><td>{plot::tick(s.rms)}</td>
            <td>{plot::tick(s.peak_to_peak)}</td><td>{plot::tick(s.min)}</td><td>{plot::tick(s.max)}</td></tr> },
        )
    };
    view! {
        <table class="data" aria-label="Signal statistics">
            <thead><tr><th>{move || signal_label(&signal_name.get())}</th><th>"Mean"</th><th>"RMS"</th><th>"Peak-to-peak"</th><th>"Min"</th><th>"Max"</th></tr></thead>
            <tbody>
                {move || row(state.data.get(), "this run")}
                {move || row(state.reference.get().map(|r| Arc::new(r.data.clone())), "reference")}
            </tbody>
        </table>
    }
}

/// Nominal canvas of the 3D surface and of the arm's top view (their
/// design size; `plot::fit` sizes them for the screen).
const SURFACE_SIZE: (u32, u32) = (900, 520);

#[component]
fn Motion3d() -> impl IntoView {
    let state = expect_context::<AppState>();
    let canvas = NodeRef::<leptos::html::Canvas>::new();
    let azimuth = kept_choice::<f64>(state, &rows::AZIMUTH);
    let elevation = kept_choice::<f64>(state, &rows::ELEVATION);
    let colours = kept_choice::<ColourMap>(state, &rows::COLOURS);
    let elastic = kept_choice::<bool>(state, &rows::ELASTIC);
    let t_from = kept_text(state, &rows::SURFACE_FROM);
    let t_to = kept_text(state, &rows::SURFACE_TO);
    let draw_ms = RwSignal::new(None::<f64>);
    // The drawn mesh's instants and positions.
    let mesh_drawn = RwSignal::new((0usize, 0usize));
    let text = RwSignal::new(ChartSize::nominal(SURFACE_SIZE.0, SURFACE_SIZE.1));
    let resized = width_changes(canvas);
    let figures = RwSignal::new(String::new());
    let figures_id = description_id();
    let sim = move || {
        if state.data_imported.get() {
            None
        } else {
            state.simulation.get()
        }
    };
    // Drawn as a piece of the page's work queue, after the section paints.
    scheduler::deferred("3D motion", move || {
        let Some(el) = canvas.get() else { return };
        let Some(css_width) = resized.track() else {
            return;
        };
        let started = browser::now_ms();
        let sizes = plot::fit(&el, css_width, SURFACE_SIZE.0, SURFACE_SIZE.1);
        if text.get_untracked() != sizes {
            text.set(sizes);
        }
        let sim = sim();
        let (title, z_label) = if elastic.get() {
            ("Elastic deflection w(x, t)", "w (m)")
        } else {
            ("Total displacement y(x, t)", "y (m)")
        };
        let Surface { x, t, z, described } = sim
            .as_ref()
            .map(|s| {
                surface_rows(
                    s,
                    elastic.get(),
                    (&t_from.get(), &t_to.get()),
                    css_width,
                    (title, z_label),
                )
            })
            .unwrap_or_else(|| Surface {
                described: describe_surface(title, z_label, &[], &[], &[]),
                ..Default::default()
            });
        mesh_drawn.set((t.len(), x.len()));
        let p = SurfacePlot {
            title: title.into(),
            x: &x,
            t: &t,
            z: &z,
            z_label: z_label.into(),
            azimuth: azimuth.get().to_radians(),
            elevation: elevation.get().to_radians(),
            colours: colours.get(),
        };
        if figures.get_untracked() != described {
            figures.set(described);
        }
        if let Err(e) = p.draw(&el, &sizes) {
            web_sys::console::warn_1(&e.into());
        }
        draw_ms.set(Some(browser::now_ms() - started));
    });
    view! {
        <canvas class="plot" role="img" aria-label="3D motion" node_ref=canvas width=SURFACE_SIZE.0 height=SURFACE_SIZE.1
            aria-describedby=figures_id.clone()
            data-draw-ms=move || format!("{:.1}", draw_ms.get().unwrap_or(0.0))
            data-text-px=move || format!("{:.2}", text.get().smallest_text_css())></canvas>
        <p class="sr-only" id=figures_id>{move || figures.get()}</p>
        <div class="plot-tools">
            <label>"Azimuth (°) " <input type="number" min="-180" max="180" step="5" class="w4" prop:value=move || azimuth.get().to_string()
                on:change=move |ev| { if let Some(v) = parse_f64(&event_target_value(&ev)) { azimuth.set(v.clamp(-180.0, 180.0)) } }/></label>
            <label>"Elevation (°) " <input type="number" min="0" max="90" step="5" class="w4" prop:value=move || elevation.get().to_string()
                on:change=move |ev| { if let Some(v) = parse_f64(&event_target_value(&ev)) { elevation.set(v.clamp(0.0, 90.0)) } }/></label>
            <label>"Colour map " <select on:change=move |ev| {
                let v = event_target_value(&ev);
                if let Some(c) = ColourMap::ALL.iter().find(|c| c.label() == v) { colours.set(*c) }
            }>{ColourMap::ALL.iter().map(|c| view! { <option selected=move || colours.get() == *c>{c.label()}</option> }).collect_view()}</select></label>
            <label>"Displacement " <select on:change=move |ev| elastic.set(event_target_value(&ev) == "elastic")>
                <option value="total" selected=move || !elastic.get()>"Total y"</option><option value="elastic" selected=move || elastic.get()>"Elastic w"</option></select></label>
            <label>"From (s) " <input type="text" class="w4" prop:value=move || t_from.get() on:change=move |ev| t_from.set(event_target_value(&ev))/></label>
            <label>"To (s) " <input type="text" class="w4" placeholder="end" prop:value=move || t_to.get() on:change=move |ev| t_to.set(event_target_value(&ev))/></label>
            <button on:click=move |_| { if let Some(el) = canvas.get() { let _ = browser::download_canvas_png(&el, "3d-motion.png"); } }>"PNG" <span class="sr-only">" of 3D motion"</span></button>
        </div>
        <p class="muted">{move || if sim().is_none() { "The 3D motion needs an FD simulation (measured data carry no surface).".to_string() } else {
            let (rows, cols) = mesh_drawn.get();
            format!("Drawn in {:.0} ms: {rows} instants × {cols} positions, the mesh decimated to what the chart shows (each time run's largest deflection kept).", draw_ms.get().unwrap_or(0.0)) }}</p>
    }
}

/// The 3D surface to draw: the kept positions, times and values (row-major)
/// and the text alternative of the whole chosen range.
#[derive(Default)]
struct Surface {
    x: Vec<f64>,
    t: Vec<f64>,
    z: Vec<f64>,
    described: String,
}

/// The surface within the chosen time range `(from, to)` (raw field text),
/// its mesh decimated to what a chart `css_width` CSS px wide shows
/// (`page::surface_mesh`); its text alternative states the range's own
/// extremes, every instant and position of it (the mesh keeps each run's
/// largest |z|, not every signed extreme).
fn surface_rows(
    sim: &Simulation,
    elastic: bool,
    (from, to): (&str, &str),
    css_width: f64,
    (title, z_label): (&str, &str),
) -> Surface {
    let s = &sim.surface;
    let nx = s.x.len();
    let t_end = s.times.last().copied().unwrap_or(0.0);
    let from = parse_f64(from.trim())
        .filter(|v| v.is_finite())
        .unwrap_or(0.0);
    let to = parse_f64(to.trim())
        .filter(|v| v.is_finite() && *v > from)
        .unwrap_or(t_end);
    // The recorded instants ascend: the range is one run of rows.
    let first = s.times.partition_point(|&t| t < from);
    let end = s.times.partition_point(|&t| t <= to);
    let source = if elastic { &s.elastic } else { &s.total };
    if end < first + 2 || nx < 2 || source.len() < end * nx {
        return Surface {
            described: describe_surface(title, z_label, &[], &[], &[]),
            ..Default::default()
        };
    }
    let rows: Vec<usize> = (first..end).collect();
    let kept = surface_mesh::mesh(source, nx, &rows, css_width);
    let mut z = Vec::with_capacity(kept.rows.len() * kept.cols.len());
    for &j in &kept.rows {
        z.extend(kept.cols.iter().map(|&i| source[j * nx + i]));
    }
    Surface {
        x: kept.cols.iter().map(|&i| s.x[i]).collect(),
        t: kept.rows.iter().map(|&j| s.times[j]).collect(),
        z,
        described: describe_surface(
            title,
            z_label,
            &s.x,
            &s.times[first..end],
            &source[first * nx..end * nx],
        ),
    }
}

#[component]
fn ArmAnimation() -> impl IntoView {
    let state = expect_context::<AppState>();
    let canvas = NodeRef::<leptos::html::Canvas>::new();
    let frame = RwSignal::new(0usize);
    let playing = RwSignal::new(false);
    let speed = kept_choice::<f64>(state, &rows::SPEED);
    let magnify = kept_choice::<f64>(state, &rows::MAGNIFY);
    let sim = move || {
        if state.data_imported.get() {
            None
        } else {
            state.simulation.get()
        }
    };
    let rows = move || sim().map_or(0, |s| s.surface.times.len());
    let text = RwSignal::new(ChartSize::nominal(SURFACE_SIZE.0, SURFACE_SIZE.1));
    let resized = width_changes(canvas);
    let figures = RwSignal::new(String::new());
    let figures_id = description_id();
    scheduler::deferred("Arm animation", move || {
        let Some(el) = canvas.get() else { return };
        let Some(css_width) = resized.track() else {
            return;
        };
        let t = plot::fit(&el, css_width, SURFACE_SIZE.0, SURFACE_SIZE.1);
        if text.get_untracked() != t {
            text.set(t);
        }
        let Some(s) = sim() else {
            figures.set("No data yet.".into());
            let _ = LinePlot::default().draw(&el, &t);
            return;
        };
        let sf = &s.surface;
        let nx = sf.x.len();
        let j = frame.get().min(sf.times.len().saturating_sub(1));
        if sf.times.is_empty() {
            return;
        }
        let total = &sf.total[j * nx..(j + 1) * nx];
        let theta = s
            .data
            .column("hub_angle")
            .and_then(|c| {
                let k = (sf.times[j] / s.data.sample_period).round() as usize;
                c.get(k.min(c.len().saturating_sub(1))).copied()
            })
            .unwrap_or(0.0);
        figures.set(surface::arm_text_alternative(
            &sf.x,
            total,
            theta,
            sf.times[j],
        ));
        if let Err(e) = surface::draw_arm(&el, &t, &sf.x, total, theta, sf.times[j], magnify.get())
        {
            web_sys::console::warn_1(&e.into());
        }
    });
    // Playback: advance frames on animation frames at the chosen speed.
    let tick_handle = StoredValue::new_local(None::<leptos::prelude::AnimationFrameRequestHandle>);
    let last = StoredValue::new(0.0_f64);
    fn schedule(
        frame: RwSignal<usize>,
        playing: RwSignal<bool>,
        speed: RwSignal<f64>,
        last: StoredValue<f64>,
        state: AppState,
        handle: StoredValue<Option<AnimationFrameRequestHandle>, LocalStorage>,
    ) {
        let h = request_animation_frame_with_handle(move || {
            if !playing.get_untracked() {
                return;
            }
            let Some(sim) = state.simulation.get_untracked() else {
                return;
            };
            let times = &sim.surface.times;
            if times.len() < 2 {
                return;
            }
            let now = browser::now_ms();
            let dt_wall = (now - last.get_value()).clamp(0.0, 100.0) / 1000.0;
            last.set_value(now);
            let dt_row = times[1] - times[0];
            let advance = ((dt_wall * speed.get_untracked()) / dt_row).max(1.0) as usize;
            let next = frame.get_untracked() + advance;
            if next >= times.len() {
                frame.set(times.len() - 1);
                playing.set(false);
                return;
            }
            frame.set(next);
            schedule(frame, playing, speed, last, state, handle);
        });
        if let Ok(h) = h {
            handle.set_value(Some(h));
        }
    }
    let toggle = move |_| {
        if playing.get() {
            playing.set(false);
            if let Some(h) = tick_handle.get_value() {
                h.cancel();
            }
        } else {
            if frame.get() + 1 >= rows() {
                frame.set(0);
            }
            last.set_value(browser::now_ms());
            playing.set(true);
            schedule(frame, playing, speed, last, state, tick_handle);
        }
    };
    view! {
        <canvas class="plot" role="img" aria-label="Arm animation" node_ref=canvas width=SURFACE_SIZE.0 height=SURFACE_SIZE.1
            aria-describedby=figures_id.clone()
            data-text-px=move || format!("{:.2}", text.get().smallest_text_css())></canvas>
        <p class="sr-only" id=figures_id>{move || figures.get()}</p>
        <div class="plot-tools">
            <button on:click=toggle disabled=move || rows() < 2>{move || if playing.get() { "Pause" } else { "Play" }}</button>
            <label>"Speed " <select on:change=move |ev| { if let Some(v) = parse_f64(&event_target_value(&ev)) { speed.set(v) } }>
                {[0.05, 0.1, 0.25, 0.5, 1.0].into_iter().map(|v| view! { <option value=v.to_string() selected=move || speed.get() == v>{format!("{v}×")}</option> }).collect_view()}
            </select></label>
            <label>"Deflection ×" <select on:change=move |ev| { if let Some(v) = parse_f64(&event_target_value(&ev)) { magnify.set(v) } }>
                {[1.0, 10.0, 50.0].into_iter().map(|v| view! { <option value=v.to_string() selected=move || magnify.get() == v>{format!("{v}")}</option> }).collect_view()}
            </select></label>
            <label class="grow">"Time " <input type="range" min="0" max=move || rows().saturating_sub(1).to_string() step="1"
                prop:value=move || frame.get().to_string()
                on:input=move |ev| { if let Ok(v) = event_target_value(&ev).parse::<usize>() { frame.set(v) } }/></label>
        </div>
    }
}
