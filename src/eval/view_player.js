// The replay player of `seqsync view` and of the report (src/eval/view.cpp writes the data; this
// file is embedded into the seqsync binary and inlined after three.js, which defines THREE).
// Every <div class="seqsync-view" id="view-ID"> of the page holds its replay as JSON in
// #view-ID-data; the player draws the scene with three.js (MuJoCo's z-up world), animates the
// bodies' poses (interpolated between frames), and drives the controls: #view-ID-play, -scrub,
// -speed, -time and the MP timeline #view-ID-timeline with the sync events marked.
// A page address ending in #t=SECONDS shows every replay at that time (for links and screenshots).
// window.seqsyncViews lists the players (time(), seek(t), play(), pause(), duration).
{
  const SVG = "http://www.w3.org/2000/svg";
  const players = [];
  window.seqsyncViews = players;

  const svgElement = (name, attrs, parent) => {
    const e = document.createElementNS(SVG, name);
    for (const [k, v] of Object.entries(attrs)) e.setAttribute(k, v);
    if (parent) parent.appendChild(e);
    return e;
  };
  const colour = (rgba) => new THREE.Color().setRGB(rgba[0], rgba[1], rgba[2], THREE.SRGBColorSpace);

  // A geom's three.js geometry in MuJoCo's conventions: sizes are half sizes and radii, cylinders
  // and capsules lie along z (three.js builds them along y).
  function geometryOf(g, meshes) {
    const s = g.size;
    switch (g.type) {
      case "plane":
        return new THREE.PlaneGeometry(s[0] > 0 ? 2 * s[0] : 20, s[1] > 0 ? 2 * s[1] : 20);
      case "sphere":
        return new THREE.SphereGeometry(s[0], 24, 16);
      case "ellipsoid":
        return new THREE.SphereGeometry(1, 24, 16).scale(s[0], s[1], s[2]);
      case "box":
        return new THREE.BoxGeometry(2 * s[0], 2 * s[1], 2 * s[2]);
      case "cylinder":
        return new THREE.CylinderGeometry(s[0], s[0], 2 * s[1], 24).rotateX(Math.PI / 2);
      case "capsule":
        return new THREE.CapsuleGeometry(s[0], 2 * s[1], 8, 16).rotateX(Math.PI / 2);
      case "mesh": {
        const m = meshes[g.mesh];
        const geometry = new THREE.BufferGeometry();
        geometry.setAttribute("position", new THREE.Float32BufferAttribute(m.vertices, 3));
        geometry.setIndex(m.faces);
        geometry.computeVertexNormals();
        return geometry;
      }
    }
    return null;
  }

  function formatTime(t) {
    return t.toFixed(2) + " s";
  }

  function Player(root) {
    const id = root.id;
    const el = (suffix) => document.getElementById(id + "-" + suffix);
    const data = JSON.parse(el("data").textContent);
    const canvas = el("canvas");
    const frames = data.frames;
    const duration = frames.t[frames.t.length - 1];
    const t0 = frames.t[0];
    let time = t0, playing = false, speed = 1, last = null, dirty = true;
    let pending = 0, token = 0;  // the requested frame's token (0: none)

    let renderer;
    try {
      renderer = new THREE.WebGLRenderer({canvas, antialias: true, preserveDrawingBuffer: true});
    } catch (e) {
      const note = document.createElement("p");
      note.className = "seqsync-view-message";
      note.textContent = "This browser cannot draw the 3D replay (no WebGL): " + e.message;
      root.insertBefore(note, canvas);
      canvas.style.display = "none";
      renderer = null;
    }
    if (renderer) {
      renderer.setPixelRatio(Math.min(window.devicePixelRatio || 1, 2));
      renderer.setSize(data.width, data.height, false);
      renderer.outputColorSpace = THREE.SRGBColorSpace;
      renderer.setClearColor(0xf4f6f8, 1);
    }

    // The scene: MuJoCo's world is z-up.
    const scene = new THREE.Scene();
    scene.add(new THREE.HemisphereLight(0xffffff, 0x606070, 2.0));
    const sun = new THREE.DirectionalLight(0xffffff, 1.6);
    sun.position.set(1.5, -2.0, 4.0);
    scene.add(sun);
    const bodies = data.bodies.map((b) => {
      const group = new THREE.Group();
      group.name = b.name;
      if (b.pose) {
        group.position.set(b.pose[0], b.pose[1], b.pose[2]);
        group.quaternion.set(b.pose[4], b.pose[5], b.pose[6], b.pose[3]);
      }
      scene.add(group);
      return group;
    });
    const moving = [];
    data.bodies.forEach((b, i) => {
      if (b.moving) moving.push(bodies[i]);
    });
    for (const g of data.geoms) {
      const geometry = geometryOf(g, data.meshes);
      if (!geometry) continue;
      const material = new THREE.MeshStandardMaterial({
        color: colour(g.rgba), roughness: 0.75, metalness: 0.05,
        transparent: g.rgba[3] < 1, opacity: g.rgba[3],
      });
      const mesh = new THREE.Mesh(geometry, material);
      mesh.position.set(g.pos[0], g.pos[1], g.pos[2]);
      mesh.quaternion.set(g.quat[1], g.quat[2], g.quat[3], g.quat[0]);
      bodies[g.body].add(mesh);
    }

    // The camera orbits `lookat` as MuJoCo's free camera does: azimuth about z, elevation (negative
    // looks down). Drag to turn, wheel to zoom.
    const cam = data.camera;
    const camera = new THREE.PerspectiveCamera(45, data.width / data.height, 0.01, 100);
    camera.up.set(0, 0, 1);
    const orbit = {azimuth: cam.azimuth, elevation: cam.elevation, distance: cam.distance};
    const lookat = new THREE.Vector3(cam.lookat[0], cam.lookat[1], cam.lookat[2]);
    function placeCamera() {
      const a = THREE.MathUtils.degToRad(orbit.azimuth), e = THREE.MathUtils.degToRad(orbit.elevation);
      // MuJoCo: the camera looks along (cos e cos a, cos e sin a, sin e) at lookat.
      const forward = new THREE.Vector3(Math.cos(e) * Math.cos(a), Math.cos(e) * Math.sin(a), Math.sin(e));
      camera.position.copy(lookat).addScaledVector(forward, -orbit.distance);
      camera.lookAt(lookat);
      dirty = true;
      schedule();
    }
    placeCamera();
    let drag = null;
    canvas.addEventListener("pointerdown", (e) => {
      drag = {x: e.clientX, y: e.clientY, azimuth: orbit.azimuth, elevation: orbit.elevation};
      canvas.setPointerCapture(e.pointerId);
    });
    canvas.addEventListener("pointermove", (e) => {
      if (!drag) return;
      orbit.azimuth = drag.azimuth - 0.4 * (e.clientX - drag.x);
      orbit.elevation = Math.max(-89, Math.min(89, drag.elevation + 0.4 * (e.clientY - drag.y)));
      placeCamera();
    });
    canvas.addEventListener("pointerup", () => { drag = null; });
    canvas.addEventListener("wheel", (e) => {
      e.preventDefault();
      orbit.distance = Math.max(0.1, Math.min(50, orbit.distance * Math.exp(0.001 * e.deltaY)));
      placeCamera();
    }, {passive: false});

    // The poses at `t`: the frames around it, positions interpolated linearly, orientations by slerp.
    const qa = new THREE.Quaternion(), qb = new THREE.Quaternion();
    function pose(t) {
      const ft = frames.t;
      let lo = 0, hi = ft.length - 1;
      while (hi - lo > 1) {
        const mid = (lo + hi) >> 1;
        if (ft[mid] <= t) lo = mid; else hi = mid;
      }
      const w = hi > lo ? Math.max(0, Math.min(1, (t - ft[lo]) / (ft[hi] - ft[lo]))) : 0;
      const a = frames.poses[lo], b = frames.poses[hi];
      moving.forEach((group, k) => {
        const o = 7 * k;
        group.position.set(a[o] + w * (b[o] - a[o]), a[o + 1] + w * (b[o + 1] - a[o + 1]), a[o + 2] + w * (b[o + 2] - a[o + 2]));
        qa.set(a[o + 4], a[o + 5], a[o + 6], a[o + 3]);
        qb.set(b[o + 4], b[o + 5], b[o + 6], b[o + 3]);
        group.quaternion.slerpQuaternions(qa, qb, w);
      });
    }

    // The timeline: one row per flow, a bar per active MP, the sync events as red marks across
    // the rows, and a cursor at the current time. Click or drag on it to seek.
    const timeline = el("timeline");
    const left = 90, right = 20, rowH = 26, width = Math.max(400, data.width), top = 6;
    const rows = data.timeline.flows;
    const height = top + rowH * rows.length + 34;
    timeline.setAttribute("width", width);
    timeline.setAttribute("height", height);
    timeline.setAttribute("viewBox", "0 0 " + width + " " + height);
    timeline.setAttribute("font-family", "sans-serif");
    timeline.setAttribute("font-size", "12");
    const plotW = width - left - right;
    const xOf = (t) => left + plotW * (t - t0) / Math.max(1e-9, duration - t0);
    rows.forEach((row, r) => {
      const y = top + rowH * r;
      svgElement("text", {x: left - 8, y: y + rowH / 2 + 4, "text-anchor": "end"}, timeline).textContent = row.name;
      for (const bar of row.bars) {
        const x = xOf(bar.from), w = Math.max(0.5, xOf(bar.to) - x);
        const rect = svgElement("rect", {x, y: y + 3, width: w, height: rowH - 6, fill: bar.colour, class: "mp"}, timeline);
        svgElement("title", {}, rect).textContent = row.name + ": " + bar.mp + " from " + formatTime(bar.from);
        if (w > 7 * bar.mp.length)
          svgElement("text", {x: x + 4, y: y + rowH / 2 + 4, fill: "white", "pointer-events": "none"}, timeline).textContent = bar.mp;
      }
    });
    const axisY = top + rowH * rows.length + 4;
    svgElement("line", {x1: left, y1: axisY, x2: left + plotW, y2: axisY, stroke: "black"}, timeline);
    const span = duration - t0, step = span > 60 ? 10 : span > 20 ? 5 : span > 8 ? 2 : 1;
    for (let s = Math.ceil(t0 / step) * step; s <= duration + 1e-9; s += step) {
      svgElement("line", {x1: xOf(s), y1: axisY, x2: xOf(s), y2: axisY + 4, stroke: "black"}, timeline);
      svgElement("text", {x: xOf(s), y: axisY + 16, "text-anchor": "middle"}, timeline).textContent = String(s);
    }
    svgElement("text", {x: left + plotW / 2, y: axisY + 29, "text-anchor": "middle"}, timeline).textContent = "time in s";
    for (const ev of data.timeline.events) {
      const x = xOf(ev.time);
      const mark = svgElement("g", {class: "sync-event"}, timeline);
      svgElement("line", {x1: x, y1: top, x2: x, y2: axisY, stroke: "#c00", "stroke-width": 2, "stroke-dasharray": "4 2"}, mark);
      svgElement("path", {d: "M" + (x - 5) + " " + top + "h10l-5 7z", fill: "#c00"}, mark);
      svgElement("title", {}, mark).textContent =
          "sync group " + ev.group + " at " + formatTime(ev.time) + ": " + ev.flows.join(", ") + " switched together";
    }
    const cursor = svgElement("line", {x1: left, y1: top, x2: left, y2: axisY, stroke: "#111", "stroke-width": 1.5}, timeline);
    const seekFromTimeline = (e) => {
      const box = timeline.getBoundingClientRect();
      const x = (e.clientX - box.left) * (width / box.width);
      seek(t0 + (x - left) / plotW * (duration - t0));
    };
    let timelineDrag = false;
    timeline.addEventListener("pointerdown", (e) => { timelineDrag = true; seekFromTimeline(e); });
    timeline.addEventListener("pointermove", (e) => { if (timelineDrag) seekFromTimeline(e); });
    window.addEventListener("pointerup", () => { timelineDrag = false; });

    // Controls.
    const play = el("play"), scrub = el("scrub"), speedSelect = el("speed"), readout = el("time");
    scrub.min = String(t0);
    scrub.max = String(duration);
    function show() {
      pose(time);
      scrub.value = String(time);
      readout.textContent = formatTime(time) + " / " + formatTime(duration);
      cursor.setAttribute("x1", xOf(time));
      cursor.setAttribute("x2", xOf(time));
      play.textContent = playing ? "Pause" : "Play";
      root.dataset.time = time.toFixed(3);
      dirty = true;
      schedule();
    }
    function draw() {
      if (!renderer) return;
      renderer.render(scene, camera);
      dirty = false;
      root.dataset.rendered = String(parseInt(root.dataset.rendered || "0", 10) + 1);
    }
    // Seeking draws at once (the scrubber follows the hand), playing once per animation frame.
    function seek(t) {
      time = Math.max(t0, Math.min(duration, t));
      show();
      draw();
    }
    function setPlaying(on) {
      if (on && time >= duration) time = t0;  // play again from the start
      playing = on;
      last = null;
      show();
    }
    play.addEventListener("click", () => setPlaying(!playing));
    scrub.addEventListener("input", () => seek(parseFloat(scrub.value)));
    speedSelect.addEventListener("change", () => { speed = parseFloat(speedSelect.value); });

    // Animation frames only while playing or after a change (an idle page costs nothing). A timer
    // stands in for a frame the browser holds back for 100 ms (headless browsers at times do).
    function schedule() {
      if (pending) return;
      const mine = (pending = ++token);
      const run = () => {
        if (pending !== mine) return;
        pending = 0;
        tick();
      };
      requestAnimationFrame(run);
      setTimeout(run, 100);
    }
    function tick() {
      const now = performance.now();
      if (playing) {
        if (last !== null) {
          time = Math.min(duration, time + speed * (now - last) / 1000);
          if (time >= duration) playing = false;
          show();
        }
        last = now;
        schedule();
      }
      if (dirty) draw();
    }
    const hash = /[#&]t=([0-9.]+)/.exec(window.location.hash);
    if (hash) time = Math.max(t0, Math.min(duration, parseFloat(hash[1])));
    show();
    draw();

    return {
      id, duration, start: t0,
      time: () => time,
      seek,
      play: () => setPlaying(true),
      pause: () => setPlaying(false),
      playing: () => playing,
      canvas,
    };
  }

  for (const root of document.querySelectorAll("div.seqsync-view")) players.push(Player(root));
}
