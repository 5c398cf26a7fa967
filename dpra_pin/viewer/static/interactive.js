// The page of `dpra view --interactive`: a meshcat scene and a panel that moves the robot.
//
// A slider posts the six actuators to /actuators (direct kinematics), the pose form posts
// a position and roll-pitch-yaw to /pose (inverse kinematics); the answer is the new
// state, and the scene replays the meshcat commands the server recorded since the last
// sync (/scene?since=N). /state is polled, so every tab follows moves made elsewhere.
// window.dpra exposes what was shown and, per move, the latency from the input event to
// the frame that shows it (performance.now(), ms).
"use strict";

(function () {
  const NAMES = ["L1", "L2", "L3", "L4", "L5", "theta6"];
  const POSE = ["x", "y", "z", "roll", "pitch", "yaw"];
  const POLL_MS = 250;
  const MAX_SAMPLES = 10000;
  const DEG = 180 / Math.PI;

  const byName = (names, tag) =>
    Object.fromEntries(names.map((n) => [n, document.querySelector(`${tag}[name="${n}"]`)]));
  const sliders = byName(NAMES, "input");
  const fields = byName(POSE, "input");
  const outputs = Object.fromEntries(
    NAMES.map((n) => [n, document.querySelector(`output[for="${n}"]`)])
  );
  const el = (id) => document.getElementById(id);

  const viewer = new MeshCat.Viewer(el("scene"));
  const dpra = (window.dpra = {
    ready: false, // the first state is drawn
    state: null, // the state shown in the panel
    sceneCount: 0, // the scene's commands replayed so far
    drawnVersion: -1, // the newest state version whose scene is drawn
    latencies: [], // one sample per move made on this page
    lastError: null, // the last refusal: {status, error, type}
    viewer: viewer,
  });

  // --- HTTP --------------------------------------------------------------------------

  async function getJSON(url) {
    const r = await fetch(url, { cache: "no-store" });
    if (!r.ok) throw new Error(`${url}: HTTP ${r.status}`);
    return r.json();
  }

  async function postJSON(url, body) {
    const r = await fetch(url, {
      method: "POST",
      headers: { "Content-Type": "application/json" },
      body: JSON.stringify(body),
    });
    let data;
    try {
      data = await r.json();
    } catch (e) {
      data = { error: `HTTP ${r.status}` };
    }
    return { ok: r.ok, status: r.status, data, timing: r.headers.get("Server-Timing") };
  }

  // --- the scene ---------------------------------------------------------------------

  function bytes(b64) {
    const s = atob(b64);
    const out = new Uint8Array(s.length);
    for (let i = 0; i < s.length; i++) out[i] = s.charCodeAt(i);
    return out;
  }

  // The time at which the next frame is rendered: meshcat renders in its own
  // requestAnimationFrame callback, registered before this one; reading a pixel waits
  // until the GPU has finished that frame.
  function drawn() {
    return new Promise((resolve) =>
      requestAnimationFrame(() => {
        if (viewer.needs_render) viewer.render();
        const gl = viewer.renderer.getContext();
        gl.readPixels(0, 0, 1, 1, gl.RGBA, gl.UNSIGNED_BYTE, new Uint8Array(4));
        resolve(performance.now());
      })
    );
  }

  let sceneChain = Promise.resolve();
  // Replay what changed since the last sync (one sync at a time, in order).
  function syncScene(version) {
    const run = async () => {
      const d = await getJSON(`/scene?since=${dpra.sceneCount}`);
      for (const c of d.commands) viewer.handle_command_bytearray(bytes(c));
      dpra.sceneCount = d.count;
      const t = await drawn();
      dpra.drawnVersion = Math.max(dpra.drawnVersion, version);
      return t;
    };
    const p = sceneChain.then(run);
    sceneChain = p.catch(() => {});
    return p;
  }

  // --- the panel ---------------------------------------------------------------------

  // toFixed without a "-0.00" for what rounds to zero
  const fixed = (x, digits) => (Math.abs(x) < 0.5 * 10 ** -digits ? 0 : x).toFixed(digits);
  const mm = (m, digits = 2) => fixed(1000 * m, digits);
  const deg = (rad, digits = 2) => fixed(DEG * rad, digits);
  const sliderText = (i, v) => (i < 5 ? `${mm(v, 1)} mm` : `${deg(v, 1)}°`);

  function labelSliders(a) {
    NAMES.forEach((n, i) => (outputs[n].textContent = sliderText(i, a[i])));
  }

  function setSliders(a) {
    NAMES.forEach((n, i) => (sliders[n].value = String(a[i])));
    labelSliders(a);
  }

  let editingPose = false;
  function setPoseFields(s) {
    const v = [...s.position, ...s.rpy];
    POSE.forEach((n, i) => (fields[n].value = fixed(v[i], 6)));
    editingPose = false;
  }

  function margin(limit) {
    return limit.unit === "m" ? `${mm(limit.margin)} mm` : `${deg(limit.margin)}°`;
  }

  function readout(s) {
    const p = s.position, c = s.central_joints;
    el("r-position").textContent = `${mm(p[0])}, ${mm(p[1])}, ${mm(p[2])} mm`;
    el("r-rpy").textContent = s.rpy.map((r) => `${deg(r)}°`).join(", ");
    el("r-central").textContent =
      `${deg(c[0])}°, ${deg(c[1])}°, ${mm(c[2])} mm, ${deg(c[3])}°, ${deg(c[4])}°, ${deg(c[5])}°`;
    el("r-iterations").textContent = s.iterations
      ? `${s.iterations[0]} + ${s.iterations[1]} (legs 1-3, legs 4-5)`
      : "none: closed-form inverse kinematics";
    const lim = el("r-limits");
    lim.className = s.within_limits ? "" : "bad";
    lim.textContent = s.within_limits
      ? `yes; closest: ${s.closest_limit.joint} (${margin(s.closest_limit)} margin)`
      : `no: ${s.limit_violations.join(", ")}`;
    const clr = el("r-clearance");
    clr.className = s.colliding_pairs.length ? "bad" : "";
    clr.textContent = `${mm(s.min_distance_m)} mm (${s.closest_pair.join(" – ")})`;
    el("r-condition").textContent =
      s.condition_number === null ? "singular" : s.condition_number.toPrecision(4);
    const drive = el("r-drive");
    if (s.drive_use === null) {
      drive.textContent = "singular configuration";
    } else {
      const k = s.drive_use.indexOf(Math.max(...s.drive_use));
      drive.className = s.drive_use[k] > 1 ? "bad" : "";
      drive.textContent =
        `max ${(100 * s.drive_use[k]).toFixed(1)}% (${NAMES[k]}); ` +
        s.drive_use.map((u, i) => `${NAMES[i]} ${(100 * u).toFixed(0)}%`).join(", ");
    }
    const warnings = [];
    if (!s.within_limits) {
      warnings.push(`Beyond the joint limits: ${s.limit_violations.join(", ")}.`);
    }
    if (s.colliding_pairs.length) {
      const pairs = s.colliding_pairs.map((pair) => pair.join(" – ")).join("; ");
      warnings.push(`Links in collision (drawn red): ${pairs}.`);
    }
    el("warning").textContent = warnings.join(" ");
  }

  // Show a state unless a newer one is shown; the sliders follow it unless this page
  // has a move of its own on the way (own: the answer to this page's move), the pose
  // fields unless they are being edited.
  function showState(s, { own = false, pose = false } = {}) {
    if (dpra.state && s.version < dpra.state.version) return false;
    dpra.state = s;
    if (!queued && (own || !inFlight)) setSliders(s.actuators);
    if (pose || !editingPose) setPoseFields(s);
    readout(s);
    return true;
  }

  function showError(message) {
    el("error").textContent = message;
  }

  // --- moves ---------------------------------------------------------------------------

  let inFlight = false;
  let queued = null; // the latest move not yet sent (a drag sends the newest only)

  async function pump() {
    if (inFlight || !queued) return;
    const move = queued;
    queued = null;
    inFlight = true;
    try {
      await send(move);
    } finally {
      inFlight = false;
      if (queued) pump();
    }
  }

  async function send(move) {
    let r;
    try {
      r = await postJSON(move.path, move.body);
    } catch (e) {
      showError(`The server does not answer (${e.message}).`);
      return;
    }
    const answered = performance.now();
    if (!r.ok) {
      dpra.lastError = { status: r.status, ...r.data };
      showError(r.data.error || `HTTP ${r.status}`);
      if (!queued && dpra.state) setSliders(dpra.state.actuators); // back where the robot is
      return;
    }
    showError("");
    showState(r.data, { own: true, pose: move.path === "/pose" });
    const t = await syncScene(r.data.version);
    if (dpra.latencies.length < MAX_SAMPLES) {
      dpra.latencies.push({
        path: move.path,
        version: r.data.version,
        input: move.time,
        answered: answered,
        drawn: t,
        ms: t - move.time,
        server: r.timing,
      });
    }
  }

  function onSlider(ev) {
    const a = NAMES.map((n) => Number(sliders[n].value));
    labelSliders(a);
    editingPose = false; // the fields follow the sliders again
    queued = { path: "/actuators", body: { actuators: a }, time: ev.timeStamp };
    pump();
  }

  function onPose(ev) {
    ev.preventDefault();
    const v = POSE.map((n) => Number(fields[n].value));
    if (!v.every(Number.isFinite) || POSE.some((n) => fields[n].value.trim() === "")) {
      showError("The tool pose needs six numbers: x, y, z in m, roll, pitch, yaw in rad.");
      return;
    }
    queued = {
      path: "/pose",
      body: { position: v.slice(0, 3), rpy: v.slice(3) },
      time: ev.timeStamp,
    };
    pump();
  }

  // --- start -------------------------------------------------------------------------

  async function poll() {
    try {
      const s = await getJSON("/state");
      el("status").textContent = `serving at ${location.host} (version ${s.version})`;
      if (!dpra.state || s.version > dpra.state.version) {
        if (showState(s)) await syncScene(s.version);
      }
    } catch (e) {
      el("status").textContent = "the server has stopped";
    }
    setTimeout(poll, POLL_MS);
  }

  async function start() {
    const config = await getJSON("/config");
    NAMES.forEach((n, i) => {
      sliders[n].min = String(config.stroke_low[i]);
      sliders[n].max = String(config.stroke_high[i]);
      sliders[n].addEventListener("input", onSlider);
    });
    const load = config.load_case;
    el("r-load").textContent =
      `(${Math.hypot(...load.force_N)} N, ${Math.hypot(...load.moment_Nm)} N·m, ` +
      `${load.payload_kg} kg)`;
    el("actuators").addEventListener("submit", (ev) => ev.preventDefault());
    el("pose").addEventListener("submit", onPose);
    el("pose").addEventListener("input", () => (editingPose = true));
    el("pose").addEventListener("keydown", (ev) => {
      if (ev.key === "Escape" && dpra.state) setPoseFields(dpra.state);
    });
    const s = await getJSON("/state");
    showState(s, { pose: true });
    await syncScene(s.version);
    dpra.ready = true;
    setTimeout(poll, POLL_MS);
  }

  start().catch((e) => {
    el("status").textContent = `cannot start: ${e.message}`;
  });
})();
