// harmex view: draws exploration runs in 3D with three.js r111 (the page's #harmex-data,
// written by src/io/view_page.cpp). Per run: the occupied cells of the map (one instanced
// mesh of cubes per height, coloured by height), the frontier cells, the travelled path
// (coloured by its length) and the camera's view at each scan; a slider over the scans
// replays scans.bin (include/harmex/io/scans_file.hpp) to show them as they were after that
// scan. window.harmexView says when the page has drawn (for scripts and the browser test).
(function () {
  'use strict';

  const data = JSON.parse(document.getElementById('harmex-data').textContent);

  // ---- scans.bin ---------------------------------------------------------------------------
  function base64Bytes(text) {
    const bin = atob(text);
    const out = new Uint8Array(bin.length);
    for (let i = 0; i < bin.length; ++i) out[i] = bin.charCodeAt(i);
    return out;
  }

  function decodeScans(bytes) {
    const dv = new DataView(bytes.buffer, bytes.byteOffset, bytes.byteLength);
    const magic = String.fromCharCode.apply(null, bytes.subarray(0, 8));
    if (magic !== 'HXSCANS1') throw new Error('scans: not a harmex scans file');
    let at = 8;
    const f64 = () => { const v = dv.getFloat64(at, true); at += 8; return v; };
    const f32 = () => { const v = dv.getFloat32(at, true); at += 4; return v; };
    const i32 = () => { const v = dv.getInt32(at, true); at += 4; return v; };
    const varint = () => {
      let v = 0, scale = 1, b;
      do {
        b = bytes[at++];
        v += (b & 0x7f) * scale;
        scale *= 128;
      } while (b & 0x80);
      return v;
    };
    const cells = () => {
      const n = varint();
      const out = new Float64Array(n);
      let i = 0;
      for (let j = 0; j < n; ++j) {
        i += varint();
        out[j] = i;
      }
      return out;
    };
    const rec = {resolution: f64(), hfov: f64(), vfov: f64(), range: f64()};
    rec.min = [i32(), i32(), i32()];
    rec.dims = [i32(), i32(), i32()];
    const n = dv.getUint32(at, true);
    at += 4;
    rec.scans = [];
    for (let k = 0; k < n; ++k) {
      const s = {scan: varint(), pathIndex: varint()};
      s.position = [f32(), f32(), f32()];
      s.yaw = f32();
      s.pitch = f32();
      s.occupiedAdded = cells();
      s.occupiedRemoved = cells();
      s.frontierAdded = cells();
      s.frontierRemoved = cells();
      rec.scans.push(s);
    }
    if (at !== bytes.length) throw new Error('scans: bytes after the last scan');
    return rec;
  }

  // ---- colours -----------------------------------------------------------------------------
  // The map is muted (slate, sage, sand by height) so that the paths, each run in its own
  // saturated family, stand out; the frontier is bright, the cameras white.
  const HEIGHT_RAMP = [[0.29, 0.33, 0.41], [0.56, 0.59, 0.47], [0.85, 0.79, 0.64]];
  const PATH_RAMPS = [
    [[1.0, 0.82, 0.25], [0.89, 0.34, 0.18]],  // yellow to red-orange
    [[0.5, 0.86, 1.0], [0.12, 0.31, 1.0]],    // cyan to blue
    [[0.96, 0.62, 1.0], [0.56, 0.2, 0.86]],   // pink to violet
    [[0.72, 1.0, 0.55], [0.18, 0.62, 0.2]],   // light to dark green
  ];
  const FRONTIER_COLOURS = [[0.22, 0.91, 0.37], [1.0, 0.31, 0.85], [0.3, 1.0, 1.0], [1.0, 1.0, 0.4]];
  const CAMERA_COLOUR = [1.0, 1.0, 1.0];
  const TRAIL_COLOUR = [0.78, 0.82, 0.87];
  const BACKGROUND = 0x15181d;

  function ramp(stops, t) {
    t = Math.min(1, Math.max(0, isFinite(t) ? t : 0));
    const x = t * (stops.length - 1);
    const i = Math.min(stops.length - 2, Math.floor(x));
    const f = x - i;
    return [0, 1, 2].map((c) => stops[i][c] + f * (stops[i + 1][c] - stops[i][c]));
  }
  const css = (c) => 'rgb(' + c.map((v) => Math.round(255 * v)).join(',') + ')';
  const gradient = (stops) =>
    'linear-gradient(to right,' + stops.map(css).join(',') + ')';
  const mix = (a, b, t) => [0, 1, 2].map((c) => a[c] + t * (b[c] - a[c]));
  const colour = (c) => new THREE.Color(c[0], c[1], c[2]);

  // ---- the runs ----------------------------------------------------------------------------
  function makeRun(src, index) {
    const rec = decodeScans(base64Bytes(src.scans_b64));
    const [nx, ny, nz] = rec.dims;
    const run = {
      index: index,
      name: src.name,
      metrics: src.metrics,
      rec: rec,
      scans: rec.scans.length,
      cells: nx * ny * nz,
      occupied: new Uint8Array(nx * ny * nz),
      frontier: new Uint8Array(nx * ny * nz),
      occupiedCount: 0,
      frontierCount: 0,
      applied: 0,  // records applied: the state after scan `applied`
      pathRamp: PATH_RAMPS[index % PATH_RAMPS.length],
      frontierColour: FRONTIER_COLOURS[index % FRONTIER_COLOURS.length],
      // Overlaid runs of one world have much the same map and frontier: the first run's
      // are shown, the others' on request.
      show: {map: index === 0, path: true, frontier: index === 0, cameras: true},
    };
    const mm = src.path_mm;
    run.path = new Float32Array(mm.length);
    for (let i = 0; i < mm.length; ++i) run.path[i] = mm[i] / 1000;
    run.lengths = src.length_mm.map((v) => v / 1000);
    run.totalLength = run.lengths.length ? run.lengths[run.lengths.length - 1] : 0;
    // One pass over every record: how many cubes each height and the frontier ever need.
    run.levelCapacity = new Int32Array(nz);
    const level = new Int32Array(nz);
    let frontierMax = 0;
    for (const s of rec.scans) {
      for (const i of s.occupiedAdded) level[Math.floor(i / (nx * ny))] += 1;
      for (const i of s.occupiedRemoved) level[Math.floor(i / (nx * ny))] -= 1;
      for (let z = 0; z < nz; ++z) run.levelCapacity[z] = Math.max(run.levelCapacity[z], level[z]);
      run.frontierCount += s.frontierAdded.length - s.frontierRemoved.length;
      frontierMax = Math.max(frontierMax, run.frontierCount);
    }
    run.frontierCount = 0;
    run.frontierCapacity = frontierMax;
    return run;
  }

  // Applies record k (0-based) forward (+1) or undoes it (-1).
  function applyRecord(run, k, dir) {
    const s = run.rec.scans[k];
    const on = dir > 0 ? 1 : 0;
    const off = 1 - on;
    for (const i of s.occupiedAdded) run.occupied[i] = on;
    for (const i of s.occupiedRemoved) run.occupied[i] = off;
    for (const i of s.frontierAdded) run.frontier[i] = on;
    for (const i of s.frontierRemoved) run.frontier[i] = off;
    run.occupiedCount += dir * (s.occupiedAdded.length - s.occupiedRemoved.length);
    run.frontierCount += dir * (s.frontierAdded.length - s.frontierRemoved.length);
  }

  function goTo(run, scans) {
    const target = Math.max(1, Math.min(run.scans, scans));
    while (run.applied < target) applyRecord(run, run.applied++, +1);
    while (run.applied > target) applyRecord(run, --run.applied, -1);
  }

  const runs = data.runs.map(makeRun);
  const maxScans = Math.max.apply(null, runs.map((r) => r.scans));

  // The heights the map ever holds, over every run: the height ramp's range.
  let zLow = Infinity, zHigh = -Infinity;
  for (const run of runs) {
    const res = run.rec.resolution;
    run.levelCapacity.forEach((c, z) => {
      if (c <= 0) return;
      const h = (run.rec.min[2] + z + 0.5) * res;
      zLow = Math.min(zLow, h);
      zHigh = Math.max(zHigh, h);
    });
  }
  if (!isFinite(zLow)) zLow = zHigh = 0;
  const heightColour = (h) => ramp(HEIGHT_RAMP, zHigh > zLow ? (h - zLow) / (zHigh - zLow) : 0.5);

  // ---- the scene ---------------------------------------------------------------------------
  const container = document.getElementById('view');
  let renderer;
  try {
    renderer = new THREE.WebGLRenderer({antialias: true, preserveDrawingBuffer: true});
  } catch (e) {
    document.getElementById('info').textContent =
        'harmex view: this browser gives the page no WebGL, which it draws with (' + e.message + ')';
    throw e;
  }
  renderer.setPixelRatio(window.devicePixelRatio || 1);
  renderer.setSize(window.innerWidth, window.innerHeight);
  container.appendChild(renderer.domElement);
  const scene = new THREE.Scene();
  scene.background = new THREE.Color(BACKGROUND);
  scene.add(new THREE.AmbientLight(0xffffff, 0.5));
  const sun = new THREE.DirectionalLight(0xffffff, 0.6);
  sun.position.set(0.35, 0.6, 1.0);
  scene.add(sun);
  const fill = new THREE.DirectionalLight(0xffffff, 0.25);
  fill.position.set(-0.7, -0.4, 0.3);
  scene.add(fill);

  // Every run's lattice box, in metres.
  const lo = new THREE.Vector3(Infinity, Infinity, Infinity);
  const hi = new THREE.Vector3(-Infinity, -Infinity, -Infinity);
  for (const run of runs) {
    const r = run.rec;
    lo.min(new THREE.Vector3(r.min[0], r.min[1], r.min[2]).multiplyScalar(r.resolution));
    hi.max(new THREE.Vector3(r.min[0] + r.dims[0], r.min[1] + r.dims[1], r.min[2] + r.dims[2])
               .multiplyScalar(r.resolution));
  }
  const centre = lo.clone().add(hi).multiplyScalar(0.5);
  const size = Math.max(hi.x - lo.x, hi.y - lo.y, hi.z - lo.z, 1e-3);

  const camera = new THREE.PerspectiveCamera(40, window.innerWidth / window.innerHeight,
                                             size / 500, size * 50);
  camera.up.set(0, 0, 1);
  camera.position.set(centre.x - 0.7 * size, centre.y - 1.15 * size, centre.z + 2.2 * size);
  const controls = new THREE.OrbitControls(camera, renderer.domElement);
  controls.target.copy(centre);
  controls.screenSpacePanning = true;
  controls.update();

  // A cube per instance: write only the translation of each instance's matrix.
  function instancedCubes(edge, material, capacity) {
    const mesh = new THREE.InstancedMesh(new THREE.BoxBufferGeometry(edge, edge, edge), material,
                                         capacity);
    const m = mesh.instanceMatrix.array;
    for (let i = 0; i < capacity; ++i) {
      m[16 * i] = m[16 * i + 5] = m[16 * i + 10] = m[16 * i + 15] = 1;
    }
    mesh.count = 0;
    mesh.frustumCulled = false;  // the bounds are the one cube's, not the instances'
    scene.add(mesh);
    return mesh;
  }

  function buildRun(run) {
    const r = run.rec;
    const [nx, ny, nz] = r.dims;
    // The map: one mesh per height; a second run's cubes carry its path's tint.
    run.levels = [];
    for (let z = 0; z < nz; ++z) {
      if (run.levelCapacity[z] <= 0) {
        run.levels.push(null);
        continue;
      }
      const h = (r.min[2] + z + 0.5) * r.resolution;
      let c = heightColour(h);
      if (run.index > 0) c = mix(c, run.pathRamp[1], 0.35);
      const mesh = instancedCubes(r.resolution, new THREE.MeshLambertMaterial({color: colour(c)}),
                                  run.levelCapacity[z]);
      mesh.userData.height = h;
      run.levels.push(mesh);
    }
    run.frontierMesh = instancedCubes(
        0.5 * r.resolution, new THREE.MeshBasicMaterial({color: colour(run.frontierColour)}),
        Math.max(1, run.frontierCapacity));

    run.pathMesh = pathMesh(run, 0.3 * r.resolution);
    scene.add(run.pathMesh);
    // The path behind walls, faint: drawn after the rest and through it.
    run.pathGhost = new THREE.Mesh(run.pathMesh.geometry, new THREE.MeshBasicMaterial({
      vertexColors: THREE.VertexColors, side: THREE.DoubleSide, transparent: true,
      opacity: 0.3, depthTest: false, depthWrite: false}));
    run.pathGhost.frustumCulled = false;
    run.pathGhost.renderOrder = 1;
    scene.add(run.pathGhost);

    // The cameras: a small pyramid at every scan (the trail), a larger one at the current.
    const trail = new Float32Array(r.scans.length * 16 * 3);
    r.scans.forEach((s, k) => frustum(r, s, Math.min(r.range, 2 * r.resolution), trail, k * 48));
    const trailGeometry = new THREE.BufferGeometry();
    trailGeometry.setAttribute('position', new THREE.BufferAttribute(trail, 3));
    run.trail = new THREE.LineSegments(
        trailGeometry, new THREE.LineBasicMaterial(
                           {color: colour(TRAIL_COLOUR), transparent: true, opacity: 0.35}));
    run.trail.frustumCulled = false;
    scene.add(run.trail);
    const current = new THREE.BufferGeometry();
    current.setAttribute('position', new THREE.BufferAttribute(new Float32Array(16 * 3), 3));
    // The current camera is seen through walls: it is where the run is.
    run.current = new THREE.LineSegments(current, new THREE.LineBasicMaterial(
        {color: colour(CAMERA_COLOUR), depthTest: false, depthWrite: false, transparent: true}));
    run.current.frustumCulled = false;
    run.current.renderOrder = 2;
    scene.add(run.current);
  }

  // The pyramid of the camera's view at scan s, `depth` metres deep, as 8 line segments
  // (camera_pose in src/core/camera.cpp: yaw about +z from +x, pitch up, roll 0).
  function frustum(r, s, depth, out, at) {
    const yaw = s.yaw * Math.PI / 180, pitch = s.pitch * Math.PI / 180;
    const f = [Math.cos(pitch) * Math.cos(yaw), Math.cos(pitch) * Math.sin(yaw), Math.sin(pitch)];
    const right = [Math.sin(yaw), -Math.cos(yaw), 0];
    const down = [f[1] * right[2] - f[2] * right[1], f[2] * right[0] - f[0] * right[2],
                  f[0] * right[1] - f[1] * right[0]];
    const tx = Math.tan(r.hfov * Math.PI / 360) * depth;
    const ty = Math.tan(r.vfov * Math.PI / 360) * depth;
    const p = s.position;
    const corner = (sx, sy) =>
        [0, 1, 2].map((c) => p[c] + depth * f[c] + sx * tx * right[c] + sy * ty * down[c]);
    const cs = [corner(-1, -1), corner(1, -1), corner(1, 1), corner(-1, 1)];
    let o = at;
    const put = (v) => {
      out[o++] = v[0];
      out[o++] = v[1];
      out[o++] = v[2];
    };
    for (let i = 0; i < 4; ++i) {
      put(p);
      put(cs[i]);
      put(cs[i]);
      put(cs[(i + 1) % 4]);
    }
  }

  // The path as a thin square tube, one prism per segment, coloured by the length travelled.
  function pathMesh(run, radius) {
    const p = run.path;
    const segments = Math.max(0, p.length / 3 - 1);
    const pos = new Float32Array(segments * 24 * 3);
    const col = new Float32Array(segments * 24 * 3);
    const total = run.totalLength > 0 ? run.totalLength : 1;
    const a = new THREE.Vector3(), b = new THREE.Vector3(), d = new THREE.Vector3();
    const u = new THREE.Vector3(), v = new THREE.Vector3();
    const up = new THREE.Vector3(0, 0, 1), side = new THREE.Vector3(1, 0, 0);
    let o = 0;
    for (let i = 0; i < segments; ++i) {
      a.fromArray(p, 3 * i);
      b.fromArray(p, 3 * i + 3);
      d.subVectors(b, a);
      if (d.lengthSq() < 1e-18) d.set(1, 0, 0);
      d.normalize();
      u.crossVectors(d, Math.abs(d.z) < 0.9 ? up : side).normalize().multiplyScalar(radius);
      v.crossVectors(d, u);
      const ring = (c) => [
        c.clone().add(u), c.clone().add(v), c.clone().sub(u), c.clone().sub(v)];
      const ra = ring(a), rb = ring(b);
      const ca = ramp(run.pathRamp, run.lengths[i] / total);
      const cb = ramp(run.pathRamp, run.lengths[i + 1] / total);
      const put = (q, c) => {
        pos[o] = q.x; pos[o + 1] = q.y; pos[o + 2] = q.z;
        col[o] = c[0]; col[o + 1] = c[1]; col[o + 2] = c[2];
        o += 3;
      };
      for (let k = 0; k < 4; ++k) {
        const k1 = (k + 1) % 4;
        put(ra[k], ca); put(ra[k1], ca); put(rb[k1], cb);
        put(ra[k], ca); put(rb[k1], cb); put(rb[k], cb);
      }
    }
    const g = new THREE.BufferGeometry();
    g.setAttribute('position', new THREE.BufferAttribute(pos, 3));
    g.setAttribute('color', new THREE.BufferAttribute(col, 3));
    const mesh = new THREE.Mesh(
        g, new THREE.MeshBasicMaterial({vertexColors: THREE.VertexColors, side: THREE.DoubleSide}));
    mesh.frustumCulled = false;
    return mesh;
  }

  runs.forEach(buildRun);

  // ---- the state at a scan -----------------------------------------------------------------
  // By default the top layer of cells (a ceiling) is cut away, so the rooms can be seen into.
  let topLayer = -Infinity;
  for (const run of runs) {
    const r = run.rec;
    topLayer = Math.max(topLayer, (r.min[2] + r.dims[2] - 1) * r.resolution);
  }
  const state = {scan: maxScans, cut: topLayer};

  function fillCubes(mesh, run, cells, nxy, nx, from, to, cut) {
    const r = run.rec;
    const m = mesh.instanceMatrix.array;
    const res = r.resolution;
    let n = 0;
    for (let i = from; i < to; ++i) {
      if (!cells[i]) continue;
      const z = Math.floor(i / nxy);
      const zc = (r.min[2] + z + 0.5) * res;
      if (zc > cut) continue;
      const y = Math.floor((i - z * nxy) / nx);
      const x = i - z * nxy - y * nx;
      const o = 16 * n++;
      m[o + 12] = (r.min[0] + x + 0.5) * res;
      m[o + 13] = (r.min[1] + y + 0.5) * res;
      m[o + 14] = zc;
    }
    mesh.count = n;
    mesh.instanceMatrix.needsUpdate = true;
  }

  function update() {
    for (const run of runs) {
      goTo(run, state.scan);
      const r = run.rec;
      const [nx, ny] = r.dims;
      const nxy = nx * ny;
      run.levels.forEach((mesh, z) => {
        if (!mesh) return;
        mesh.visible = run.show.map && mesh.userData.height <= state.cut;
        if (mesh.visible) fillCubes(mesh, run, run.occupied, nxy, nx, z * nxy, (z + 1) * nxy, state.cut);
      });
      run.frontierMesh.visible = run.show.frontier;
      if (run.show.frontier) fillCubes(run.frontierMesh, run, run.frontier, nxy, nx, 0, run.cells, state.cut);
      const s = r.scans[run.applied - 1];
      run.pathMesh.visible = run.pathGhost.visible = run.show.path;
      run.pathMesh.geometry.setDrawRange(0, 24 * Math.min(s.pathIndex, run.path.length / 3 - 1));
      run.trail.visible = run.current.visible = run.show.cameras;
      run.trail.geometry.setDrawRange(0, 16 * (run.applied - 1));
      const cur = run.current.geometry.attributes.position;
      frustum(r, s, Math.min(r.range, 6 * r.resolution), cur.array, 0);
      cur.needsUpdate = true;
    }
    updatePanels();
    render();
  }

  function render() {
    renderer.render(scene, camera);
  }

  // ---- the panels --------------------------------------------------------------------------
  const el = (tag, attrs, children) => {
    const e = document.createElement(tag);
    Object.entries(attrs || {}).forEach(([k, v]) => {
      if (k === 'style') e.style.cssText = v;
      else if (k === 'text') e.textContent = v;
      else e.setAttribute(k, v);
    });
    (children || []).forEach((c) => e.appendChild(typeof c === 'string' ? document.createTextNode(c) : c));
    return e;
  };
  const fixed = (v, p) => (typeof v === 'number' && isFinite(v) ? v.toFixed(p) : '-');
  const percent = (v) => (typeof v === 'number' ? (100 * v).toFixed(1) + ' %' : '-');
  const label = (run) => run.metrics.planner + (runs.length > 1 ? ' (' + run.name + ')' : '');

  const info = document.getElementById('info');
  const worlds = Array.from(new Set(runs.map((r) => r.metrics.world)));
  info.appendChild(el('h1', {text: worlds.join(' / ')}));
  const liveCells = [];
  for (const run of runs) {
    const m = run.metrics;
    const live = el('td', {class: 'v'});
    liveCells.push(live);
    info.appendChild(el('div', {class: 'run'}, [
      el('div', {class: 'row'}, [
        el('span', {class: 'ramp', style: 'width:28px;background:' + gradient(run.pathRamp)}),
        el('b', {text: m.planner}), ' ', el('span', {class: 'muted', text: run.name}),
      ]),
      el('table', {}, [
        el('tr', {}, [el('td', {text: 'world'}), el('td', {class: 'v', text: m.world + ' (' + m.mode + ', seed ' + m.seed + ')'})]),
        el('tr', {}, [el('td', {text: 'path length'}), el('td', {class: 'v', text: fixed(m.path_length_m, 1) + ' m'})]),
        el('tr', {}, [el('td', {text: 'scans'}), el('td', {class: 'v', text: String(m.scans)})]),
        el('tr', {title: m.termination_message || ''}, [el('td', {text: 'termination'}), el('td', {class: 'v', text: m.termination})]),
        el('tr', {}, [el('td', {text: 'coverage'}), el('td', {class: 'v', text: 'surface ' + percent(m.explored_surface_fraction) + ', volume ' + percent(m.explored_volume_fraction)})]),
        el('tr', {}, [el('td', {text: 'at this scan'}), live]),
      ]),
    ]));
  }

  const legend = document.getElementById('legend');
  legend.appendChild(el('div', {class: 'row'}, [
    'height', el('span', {class: 'ramp', style: 'background:' + gradient(HEIGHT_RAMP)}),
    fixed(zLow, 1) + ' to ' + fixed(zHigh, 1) + ' m']));
  for (const run of runs) {
    const who = runs.length > 1 ? ' (' + run.metrics.planner + ')' : '';
    legend.appendChild(el('div', {class: 'row'}, [
      'path' + who, el('span', {class: 'ramp', style: 'background:' + gradient(run.pathRamp)}),
      '0 to ' + fixed(run.totalLength, 1) + ' m']));
    legend.appendChild(el('div', {class: 'row'}, [
      el('span', {class: 'swatch', style: 'background:' + css(run.frontierColour)}),
      'frontier cells' + who]));
  }
  legend.appendChild(el('div', {class: 'row'}, [
    el('span', {class: 'swatch', style: 'background:' + css(CAMERA_COLOUR)}),
    'camera at the scan, ',
    el('span', {class: 'swatch', style: 'background:' + css(TRAIL_COLOUR) + ';opacity:0.5'}),
    'at the scans before']));
  legend.appendChild(el('div', {class: 'row muted', text: 'drag: orbit, right-drag: pan, wheel: zoom'}));

  const controlsBox = document.getElementById('controls');
  const play = el('button', {id: 'play', text: 'play'});
  const slider = el('input', {id: 'scan', type: 'range', min: '1', max: String(maxScans), step: '1'});
  const scanLabel = el('span', {id: 'scan-label'});
  controlsBox.append(play, slider, scanLabel);
  for (const run of runs) {
    const who = runs.length > 1 ? run.metrics.planner + ': ' : '';
    for (const key of ['map', 'path', 'frontier', 'cameras']) {
      const box = el('input', {type: 'checkbox'});
      box.checked = run.show[key];
      box.addEventListener('change', () => {
        run.show[key] = box.checked;
        update();
      });
      controlsBox.append(el('label', {}, [box, (key === 'map' ? who : '') + key]));
    }
  }
  const cutSlider = el('input', {id: 'cut', type: 'range', min: String(zLow - 1e-3),
                                 max: String(zHigh + 1e-3), step: 'any', style: 'flex:0 1 120px'});
  const cutLabel = el('span', {});
  controlsBox.append(el('label', {text: 'cut above'}), cutSlider, cutLabel);

  function updatePanels() {
    slider.value = String(state.scan);
    cutSlider.value = String(Math.min(state.cut, zHigh + 1e-3));
    cutLabel.textContent = state.cut >= zHigh ? 'none' : fixed(state.cut, 2) + ' m';
    scanLabel.textContent = 'scan ' + state.scan + ' / ' + maxScans;
    runs.forEach((run, i) => {
      const s = run.rec.scans[run.applied - 1];
      liveCells[i].textContent = 'scan ' + run.applied + ': ' + run.frontierCount +
          ' frontier, ' + run.occupiedCount + ' occupied, ' +
          fixed(run.lengths[Math.min(s.pathIndex, run.lengths.length - 1)], 1) + ' m';
    });
  }

  function setScan(k, fromUser) {
    state.scan = Math.max(1, Math.min(maxScans, Math.round(k)));
    update();
    if (fromUser) history.replaceState(null, '', '#scan=' + state.scan);
  }

  slider.addEventListener('input', () => setScan(Number(slider.value), true));
  cutSlider.addEventListener('input', () => {
    state.cut = Number(cutSlider.value);
    update();
  });

  let timer = null;
  const stop = () => {
    clearInterval(timer);
    timer = null;
    play.textContent = 'play';
  };
  play.addEventListener('click', () => {
    if (timer) return stop();
    if (state.scan >= maxScans) setScan(1, true);
    const step = Math.max(1, Math.round(maxScans / 400));  // a long run plays in ~20 s
    play.textContent = 'pause';
    timer = setInterval(() => {
      setScan(state.scan + step, true);
      if (state.scan >= maxScans) stop();
    }, 50);
  });

  // #scan=K (or last), #cut=Z: where to open.
  function readFragment() {
    const params = new URLSearchParams(window.location.hash.replace(/^#/, ''));
    if (params.has('cut') && isFinite(Number(params.get('cut')))) state.cut = Number(params.get('cut'));
    const k = params.get('scan');
    if (k === 'last' || k === null) state.scan = maxScans;
    else if (isFinite(Number(k))) state.scan = Math.max(1, Math.min(maxScans, Math.round(Number(k))));
  }
  window.addEventListener('hashchange', () => {
    readFragment();
    update();
  });
  window.addEventListener('resize', () => {
    camera.aspect = window.innerWidth / window.innerHeight;
    camera.updateProjectionMatrix();
    renderer.setSize(window.innerWidth, window.innerHeight);
    render();
  });
  controls.addEventListener('change', render);

  readFragment();
  update();
  window.harmexView = {
    ready: true,
    get scan() { return state.scan; },
    scans: maxScans,
    runs: runs.map((r) => ({name: r.name, planner: r.metrics.planner, scans: r.scans})),
    setScan: (k) => setScan(k, false),
  };
  document.body.dataset.ready = '1';
})();
