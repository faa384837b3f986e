// Where a DevTools trace's main-thread time went (issue 24), for a trace
// that tests/bench/page.mjs kept (`--trace --trace-out FILE`: FILE.4x.json):
// the longest tasks of the page's main thread by thread time, a microtask
// checkpoint that runs outside any task counted as a task of its own (the
// first mount runs in one, after the module's instantiation, which a sum
// of `RunTask` events misses), each with the wasm functions compiled
// lazily inside it (V8 compiles a wasm function on its first call).
// With WASM, a build with its name section (`wasm-bindgen --keep-debug`,
// then `wasm-opt -g`: docs/performance.md), the compiled functions are
// named, the longest first. Thread time moves with the machine's load
// (a loaded run's can be twice an idle one's); the counts do not.
//
//     node tests/bench/trace-tasks.mjs FILE.4x.json [WASM] [--top N]
import fs from "node:fs";

const args = process.argv.slice(2);
const top = args.includes("--top") ? Number(args[args.indexOf("--top") + 1]) : 4;
const [traceFile, wasmFile] = args.filter((a, i) => !a.startsWith("--") && args[i - 1] !== "--top");

/** Function index -> name, from a module's "name" section. */
function functionNames(file) {
  const names = new Map();
  if (!file) return names;
  const mod = new WebAssembly.Module(fs.readFileSync(file));
  const section = WebAssembly.Module.customSections(mod, "name")[0];
  if (!section) return names;
  const b = new Uint8Array(section);
  let p = 0;
  const leb = () => {
    let r = 0, s = 0, x;
    do { x = b[p++]; r |= (x & 0x7f) << s; s += 7; } while (x & 0x80);
    return r >>> 0;
  };
  while (p < b.length) {
    const id = b[p++];
    const size = leb();
    const end = p + size;
    if (id === 1) {
      for (let n = leb(); n > 0; n--) {
        const index = leb();
        const len = leb();
        names.set(index, new TextDecoder().decode(b.subarray(p, p + len)).replace(/::h[0-9a-f]{16}/, ""));
        p += len;
      }
    }
    p = end;
  }
  return names;
}

const events = JSON.parse(fs.readFileSync(traceFile)).traceEvents;
// The page's main thread: the one navigated (a cold visit's trace), or in
// a step's trace (`--trace-step`, no navigation) the renderer's main
// thread that ran the most tasks.
function pageThread() {
  const nav = events.find((e) => e.name === "navigationStart" && e.args?.data?.isLoadingMainFrame);
  if (nav) return nav;
  const runs = new Map();
  for (const e of events) {
    if (e.name === "ThreadControllerImpl::RunTask") runs.set(`${e.pid}:${e.tid}`, (runs.get(`${e.pid}:${e.tid}`) || 0) + 1);
  }
  const mains = events.filter((e) => e.name === "thread_name" && e.args?.name === "CrRendererMain");
  const best = mains.sort((a, b) => (runs.get(`${b.pid}:${b.tid}`) || 0) - (runs.get(`${a.pid}:${a.tid}`) || 0))[0];
  if (!best) throw new Error(`${traceFile}: no renderer main thread`);
  const ts = Math.min(...events.filter((e) => e.pid === best.pid && e.tid === best.tid && e.ts > 0).map((e) => e.ts));
  return { pid: best.pid, tid: best.tid, ts };
}
const nav = pageThread();
const main = events.filter((e) => e.pid === nav.pid && e.tid === nav.tid && e.ph === "X" && e.ts >= nav.ts);
const tasks = main.filter((e) => e.name === "ThreadControllerImpl::RunTask");
const insideTask = (e) => tasks.some((t) => e.ts >= t.ts && e.ts < t.ts + t.dur);
const loose = main.filter((e) => e.name === "BlinkScheduler_PerformMicrotaskCheckpoint" && !insideTask(e));
// The task that starts the trace's CPU profiler (a step's trace begins with
// it) is the recording's, not the page's.
const profilerStart = main.filter((e) => e.name === "CpuProfiler::StartProfiling");
const recording = (t) => profilerStart.some((e) => e.ts >= t.ts && e.ts <= t.ts + t.dur);
const names = functionNames(wasmFile);
const ms = (us) => (us / 1000).toFixed(0);
for (const t of [...tasks, ...loose].filter((t) => !recording(t)).sort((a, b) => (b.tdur || 0) - (a.tdur || 0)).slice(0, top)) {
  const kind = t.name === "ThreadControllerImpl::RunTask" ? "task" : "microtask checkpoint";
  const lazy = main
    .filter((e) => e.name === "wasm.CompileLazy" && e.ts >= t.ts && e.ts <= t.ts + t.dur)
    .sort((a, b) => (b.tdur || 0) - (a.tdur || 0));
  const compile = lazy.reduce((s, e) => s + (e.tdur || 0), 0);
  console.log(`${kind} at ${ms(t.ts - nav.ts)} ms: thread ${ms(t.tdur || 0)} ms, wall ${ms(t.dur)} ms; ${lazy.length} wasm functions compiled (${ms(compile)} ms)`);
  if (names.size) {
    for (const e of lazy.slice(0, 8)) {
      console.log(`  ${((e.tdur || 0) / 1000).toFixed(1).padStart(5)} ms ${names.get(e.args.func_index) ?? `#${e.args.func_index}`}`);
    }
  }
}
