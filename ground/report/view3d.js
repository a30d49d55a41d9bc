// The mission report's 3-D view (view3d.py packs window.MCQ_VIEW3D): the
// map's occupied cells coloured by height, the trajectory coloured by phase,
// goals, re-positions, fault events and the take-off point, in the world
// frame (z up). #view3d-status says "ok: ..." once drawn, "error: ..." if not;
// the headless-browser test reads it.
(function () {
  "use strict";
  const status = document.getElementById("view3d-status");
  const setStatus = (text) => { if (status) status.textContent = text; };
  const errors = window.MCQ_VIEW3D_ERRORS || [];
  window.addEventListener("error", (e) => setStatus("error: " + e.message));
  const el = document.getElementById("view3d");
  const data = window.MCQ_VIEW3D;
  if (!el || !data) return setStatus("error: no data");
  if (window.location.hash === "#view3d") {
    // The view alone, filling the window (a link to share, and the test's screenshot).
    // A style rule, so that the parts of the page parsed after this script are hidden too.
    const style = document.createElement("style");
    style.textContent = "body{margin:0} body>*:not(#view3d){display:none}";
    document.head.appendChild(style);
    el.style.height = window.innerHeight + "px";
  }

  const floats = (b64) => {
    const bin = atob(b64);
    const bytes = new Uint8Array(bin.length);
    for (let i = 0; i < bin.length; ++i) bytes[i] = bin.charCodeAt(i);
    return new Float32Array(bytes.buffer);
  };
  const bytesOf = (b64) => Uint8Array.from(atob(b64), (c) => c.charCodeAt(0));

  if (typeof THREE === "undefined" || !THREE.OrbitControls) {
    el.textContent = "three.js did not load: the 3-D view cannot be drawn.";
    return setStatus("error: three.js did not load" + (errors.length ? ": " + errors.join("; ") : ""));
  }
  let renderer;
  try {
    renderer = new THREE.WebGLRenderer({ antialias: true, preserveDrawingBuffer: true });
  } catch (err) {
    el.textContent = "This browser gives no WebGL: the 3-D view cannot be drawn.";
    return setStatus("error: no WebGL (" + err.message + ")");
  }
  const width = el.clientWidth || 800, height = el.clientHeight || 600;
  renderer.setPixelRatio(window.devicePixelRatio || 1);
  renderer.setSize(width, height);
  el.appendChild(renderer.domElement);
  const scene = new THREE.Scene();
  scene.background = new THREE.Color(0x111111);
  const box = new THREE.Box3();

  // The markers and the trajectory are drawn over the map (no depth test), so
  // the tube's ceiling does not hide them.
  const onTop = (obj) => { obj.material.depthTest = false; obj.renderOrder = 1; return obj; };
  const points = (positions, colour, size, vertexColours) => {
    const g = new THREE.BufferGeometry();
    g.setAttribute("position", new THREE.BufferAttribute(positions, 3));
    if (vertexColours) g.setAttribute("color", new THREE.BufferAttribute(vertexColours, 3));
    const m = new THREE.PointsMaterial({ size: size, sizeAttenuation: true,
                                         color: vertexColours ? 0xffffff : colour,
                                         vertexColors: !!vertexColours });
    const p = new THREE.Points(g, m);
    g.computeBoundingBox();
    if (positions.length) box.union(g.boundingBox);
    scene.add(p);
    return p;
  };

  // Map: occupied cells, coloured from blue (low) to yellow (high).
  if (data.map.count > 0) {
    const pos = floats(data.map.positions);
    let zmin = Infinity, zmax = -Infinity;
    for (let i = 2; i < pos.length; i += 3) { zmin = Math.min(zmin, pos[i]); zmax = Math.max(zmax, pos[i]); }
    const col = new Float32Array(pos.length);
    const c = new THREE.Color();
    for (let i = 0; i < pos.length; i += 3) {
      const s = zmax > zmin ? (pos[i + 2] - zmin) / (zmax - zmin) : 0.5;
      c.setHSL(0.62 - 0.48 * s, 0.55, 0.32 + 0.25 * s);
      col[i] = c.r; col[i + 1] = c.g; col[i + 2] = c.b;
    }
    points(pos, 0, 0.12, col);
  }
  // Trajectory: one line, each vertex in its phase's colour.
  if (data.track.count > 1) {
    const pos = floats(data.track.positions);
    const phase = bytesOf(data.track.phase);
    const palette = data.track.colours.map((h) => new THREE.Color(h));
    const col = new Float32Array(pos.length);
    for (let i = 0; i < phase.length; ++i) {
      const c = palette[phase[i]] || new THREE.Color(0xbdbdbd);
      col[3 * i] = c.r; col[3 * i + 1] = c.g; col[3 * i + 2] = c.b;
    }
    const g = new THREE.BufferGeometry();
    g.setAttribute("position", new THREE.BufferAttribute(pos, 3));
    g.setAttribute("color", new THREE.BufferAttribute(col, 3));
    scene.add(onTop(new THREE.Line(g, new THREE.LineBasicMaterial({ vertexColors: true }))));
    g.computeBoundingBox();
    box.union(g.boundingBox);
  }
  if (data.goals.count) onTop(points(floats(data.goals.positions), 0xffffff, 0.35));
  if (data.repositions.count) onTop(points(floats(data.repositions.positions), 0x00e5ff, 0.6));
  if (data.faults.count) onTop(points(floats(data.faults.positions), 0xff1744, 0.8));
  if (data.start) onTop(points(new Float32Array(data.start), 0x76ff03, 0.8));

  // Camera: z up, looking at the whole scene from above and to the side.
  const centre = new THREE.Vector3(), size = new THREE.Vector3();
  box.getCenter(centre);
  box.getSize(size);
  const span = Math.max(size.x, size.y, size.z, 1);
  const camera = new THREE.PerspectiveCamera(50, width / height, span / 1000, span * 20);
  camera.up.set(0, 0, 1);
  camera.position.set(centre.x - 0.6 * span, centre.y - 0.8 * span, centre.z + 0.7 * span);
  const controls = new THREE.OrbitControls(camera, renderer.domElement);
  controls.target.copy(centre);
  controls.update();
  const draw = () => renderer.render(scene, camera);
  controls.addEventListener("change", draw);
  window.addEventListener("resize", () => {
    const w = el.clientWidth, h = el.clientHeight;
    camera.aspect = w / h;
    camera.updateProjectionMatrix();
    renderer.setSize(w, h);
    draw();
  });
  draw();
  if (errors.length) return setStatus("error: " + errors.join("; "));
  setStatus("ok: " + data.map.count + " map points, " + data.track.count + " trajectory samples, " +
            data.goals.count + " goals, " + data.repositions.count + " re-positions, " +
            data.faults.count + " fault events");
})();
