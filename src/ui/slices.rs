//! Long main-thread work in slices: a run advances for about [`SLICE_MS`]
//! per browser task, so the page keeps painting and answering input. Used by
//! the simulation and the controller test-bed (training and the GA go to the
//! worker instead).

use super::browser;

/// Longest stretch of work per browser task, ms: under the 50 ms at which a
/// task counts as long and the page starts to feel stuck.
pub const SLICE_MS: f64 = 25.0;

/// Runs `run` to completion in slices. `advance(run, chunk)` takes a chunk of
/// work and says whether the run is complete; the first slice runs now, the
/// rest in later tasks while `current()` holds (a newer run or Cancel makes
/// it false). `progress` sees the run after each unfinished slice, `done`
/// gets the completed run and `failed` the first error. Returns whether the
/// run continues in the background.
pub fn run_in_slices<R: 'static, E: 'static>(
    mut run: R,
    advance: fn(&mut R) -> Result<bool, E>,
    current: impl Fn() -> bool + 'static,
    progress: impl Fn(&R) + 'static,
    done: impl FnOnce(R) + 'static,
    failed: impl FnOnce(E) + 'static,
) -> bool {
    match slice(&mut run, advance) {
        Ok(true) => {
            done(run);
            return false;
        }
        Ok(false) => progress(&run),
        Err(e) => {
            failed(e);
            return false;
        }
    }
    wasm_bindgen_futures::spawn_local(async move {
        loop {
            browser::next_task().await;
            if !current() {
                return;
            }
            match slice(&mut run, advance) {
                Ok(true) => return done(run),
                Ok(false) => progress(&run),
                Err(e) => return failed(e),
            }
        }
    });
    true
}

/// Calls `advance` for about [`SLICE_MS`]; `Ok(true)` when the run is complete.
fn slice<R, E>(run: &mut R, advance: fn(&mut R) -> Result<bool, E>) -> Result<bool, E> {
    let started = browser::now_ms();
    loop {
        if advance(run)? {
            return Ok(true);
        }
        if browser::now_ms() - started > SLICE_MS {
            return Ok(false);
        }
    }
}
