// The run report's 3D replay (three.js r111 from Debian's libjs-three, global THREE).
//
// Inputs, set by the <script> files beside it (app/report/report.cc writes them):
//   window.QUADSIM_SCENE: the URDF tree (links with visuals, joints with their
//     log channel), meshes as triangles, the terrain, pushes and events;
//   window.QUADSIM_LOG: the log's replay channels as columns, at log.rate_hz.
// The robot is posed by forward kinematics of the URDF tree from the logged
// base pose and joint angles, interpolated between log rows (positions and
// angles linearly, the base orientation by slerp): the log rate bounds how
// smooth the replay can be.
//
// The URL hash sets the start: report.html#t=1.5 (a list, t=1.5,2.25, poses
// the page at each and reports all); &test=1 also exercises the controls. The
// page writes its self-check into <pre id="quadsim-test"> as JSON (errors,
// canvas coverage, displayed poses, control effects) for the browser tests.
(function () {
  'use strict';
  var startMs = performance.now();  // scripts before this one (three.js, scene, log) loaded and ran
  var SCENE = window.QUADSIM_SCENE;
  var LOG = window.QUADSIM_LOG;
  var kLegs = ['FR', 'FL', 'RR', 'RL'];
  var kSkyColour = 0xdbe5f2;
  var kForceScale_m_per_N = 0.002;        // a 100 N ground force is a 0.2 m arrow
  var kPushScale_m_per_N = 0.004;
  var kMarkerLift_m = 0.006;              // footholds drawn this far above a foot's lowest point: soft contacts sink ~3 mm
  var kSliderSteps = 10000;
  var kCanvasAspect = 0.5625;             // 16:9
  var kBlankTolerance = 8;                // per channel, of 255: a pixel this close to the sky is background
  var kMinCoveredFraction = 0.01;         // a canvas with less than 1 % non-sky pixels counts as blank

  THREE.Object3D.DefaultUp.set(0, 0, 1);  // the world is z up, as in the simulator

  var ch = LOG.channels;
  var times = ch.time_s;
  var rows = times.length;
  var t0 = times[0], t1 = times[rows - 1];

  // --- Time: the row before t and the fraction to the next one.
  function sampleAt(t) {
    if (t <= t0) return { i: 0, a: 0 };
    if (t >= t1) return { i: rows - 1, a: 0 };
    var lo = 0, hi = rows - 1;
    while (hi - lo > 1) {
      var mid = (lo + hi) >> 1;
      if (times[mid] <= t) lo = mid; else hi = mid;
    }
    return { i: lo, a: (t - times[lo]) / (times[lo + 1] - times[lo]) };
  }
  function value(name, s) {
    var v = ch[name];
    if (!v) return null;
    if (s.a === 0) return v[s.i];
    return v[s.i] + s.a * (v[s.i + 1] - v[s.i]);
  }
  // 0/1 channels and events are not interpolated: the nearest row counts.
  function flag(name, s) {
    var v = ch[name];
    if (!v) return false;
    return v[s.a < 0.5 ? s.i : Math.min(s.i + 1, rows - 1)] > 0.5;
  }
  function vec(prefix, suffix, s) {
    var x = value(prefix + 'x' + suffix, s), y = value(prefix + 'y' + suffix, s), z = value(prefix + 'z' + suffix, s);
    return x === null || y === null || z === null ? null : new THREE.Vector3(x, y, z);
  }
  function has(name) { return !!ch[name]; }
  function quatRpy(i) {
    return new THREE.Quaternion().setFromEuler(
      new THREE.Euler(ch.base_roll_rad[i], ch.base_pitch_rad[i], ch.base_yaw_rad[i], 'ZYX'));  // R = Rz Ry Rx
  }

  // --- The robot: one group per link, posed in world coordinates each frame.
  var scene = new THREE.Scene();
  scene.background = new THREE.Color(kSkyColour);
  scene.fog = new THREE.Fog(kSkyColour, 8, 30);  // the far ground fades into the sky instead of aliasing
  var robot = SCENE.robot;
  function material(rgba) {
    return new THREE.MeshLambertMaterial({ color: new THREE.Color(rgba[0], rgba[1], rgba[2]),
      transparent: rgba[3] < 1, opacity: rgba[3] });
  }
  function localPose(o, v) {
    o.position.set(v.p[0], v.p[1], v.p[2]);
    o.quaternion.set(v.q[0], v.q[1], v.q[2], v.q[3]);
  }
  var linkObjects = robot.links.map(function (link) {
    var g = new THREE.Group();
    g.name = link.name;
    g.matrixAutoUpdate = false;
    link.visuals.forEach(function (v) {
      // A zero-size primitive draws nothing (three.js would take 0 as its default size, 1 m).
      if ((v.type === 'sphere' || v.type === 'cylinder') && !(v.radius > 0)) return;
      if (v.type === 'box' && !(v.size[0] > 0 && v.size[1] > 0 && v.size[2] > 0)) return;
      if (v.type === 'cylinder' && !(v.length > 0)) return;
      var o;
      if (v.type === 'box') {
        o = new THREE.Mesh(new THREE.BoxBufferGeometry(v.size[0], v.size[1], v.size[2]), material(v.rgba));
      } else if (v.type === 'sphere') {
        o = new THREE.Mesh(new THREE.SphereBufferGeometry(v.radius, 20, 14), material(v.rgba));
      } else if (v.type === 'cylinder') {
        var geo = new THREE.CylinderBufferGeometry(v.radius, v.radius, v.length, 24);
        geo.rotateX(Math.PI / 2);  // three.js cylinders run along y, URDF ones along z
        o = new THREE.Mesh(geo, material(v.rgba));
      } else {
        o = new THREE.Group();
        robot.meshes[v.mesh].parts.forEach(function (part) {
          var geo = new THREE.BufferGeometry();
          geo.setAttribute('position', new THREE.Float32BufferAttribute(part.positions, 3));
          geo.computeVertexNormals();
          var c = [v.rgba[0] * part.rgba[0], v.rgba[1] * part.rgba[1], v.rgba[2] * part.rgba[2], v.rgba[3]];
          o.add(new THREE.Mesh(geo, material(c)));
        });
        o.scale.set(v.scale[0], v.scale[1], v.scale[2]);
      }
      localPose(o, v);
      g.add(o);
    });
    scene.add(g);
    return g;
  });
  var jointPoses = robot.joints.map(function (j) {
    return new THREE.Matrix4().compose(new THREE.Vector3(j.p[0], j.p[1], j.p[2]),
      new THREE.Quaternion(j.q[0], j.q[1], j.q[2], j.q[3]), new THREE.Vector3(1, 1, 1));
  });
  function linkIndex(name) {
    for (var l = 0; l < robot.links.length; ++l) if (robot.links[l].name === name) return l;
    return -1;
  }

  // Forward kinematics: the root at the logged base pose, each child at parent * T_PJ * rotation(axis, q).
  var rotation = new THREE.Matrix4(), axis = new THREE.Vector3();
  function poseRobot(s) {
    var j1 = Math.min(s.i + 1, rows - 1);
    var q = quatRpy(s.i).slerp(quatRpy(j1), s.a);
    var p = new THREE.Vector3(value('base_x_m', s), value('base_y_m', s), value('base_z_m', s));
    linkObjects[0].matrix.compose(p, q, new THREE.Vector3(1, 1, 1));
    robot.joints.forEach(function (j, k) {
      var m = linkObjects[j.child].matrix;
      m.multiplyMatrices(linkObjects[j.parent].matrix, jointPoses[k]);
      if (j.movable && j.channel && has(j.channel)) {
        axis.set(j.axis[0], j.axis[1], j.axis[2]);
        m.multiply(rotation.makeRotationAxis(axis, value(j.channel, s)));
      }
    });
    linkObjects.forEach(function (o) { o.matrixWorldNeedsUpdate = true; });
  }

  // --- Ground and terrain.
  function addGround() {
    var t = SCENE.terrain;
    if (t.type === 'grid') {
      var geo = new THREE.PlaneBufferGeometry((t.nx - 1) * t.spacing_m, (t.ny - 1) * t.spacing_m, t.nx - 1, t.ny - 1);
      var pos = geo.attributes.position;
      var lo = Infinity, hi = -Infinity;
      t.heights_m.forEach(function (h) { lo = Math.min(lo, h); hi = Math.max(hi, h); });
      var colours = [];
      // PlaneGeometry's vertices run +x along a row, rows from +y down: flip rows.
      for (var v = 0; v < pos.count; ++v) {
        var i = v % t.nx, jr = Math.floor(v / t.nx), j = t.ny - 1 - jr;
        var h = t.heights_m[j * t.nx + i];
        pos.setXYZ(v, t.x0_m + i * t.spacing_m, t.y0_m + j * t.spacing_m, h);
        var k = hi > lo ? (h - lo) / (hi - lo) : 0.5;  // shade by height
        colours.push(0.45 + 0.35 * k, 0.50 + 0.25 * k, 0.40 + 0.2 * k);
      }
      geo.setAttribute('color', new THREE.Float32BufferAttribute(colours, 3));
      geo.computeVertexNormals();
      scene.add(new THREE.Mesh(geo, new THREE.MeshLambertMaterial({ vertexColors: THREE.VertexColors, side: THREE.DoubleSide })));
    } else {
      var plane = new THREE.Mesh(new THREE.PlaneBufferGeometry(200, 200), new THREE.MeshLambertMaterial({ color: 0xb8bfb0 }));
      scene.add(plane);
      var grid = new THREE.GridHelper(40, 80, 0x6f7a70, 0x949e92);  // 0.5 m squares
      grid.rotateX(Math.PI / 2);
      grid.position.z = 0.001;
      scene.add(grid);
    }
  }
  addGround();
  scene.add(new THREE.HemisphereLight(0xffffff, 0x667055, 0.75));
  var sun = new THREE.DirectionalLight(0xffffff, 0.65);
  sun.position.set(0.55, 0.3, 1.0);
  scene.add(sun);

  // --- Overlays, each a group a toggle shows or hides; only those the log carries.
  var overlays = {};
  var notes = [];
  function overlay(key, label, available, on, missing) {
    if (!available) { notes.push('No ' + label + ': ' + missing + '.'); return null; }
    var g = new THREE.Group();
    g.visible = on;
    scene.add(g);
    overlays[key] = { group: g, label: label };
    return g;
  }
  // A solid arrow along +y of its group (three.js's ArrowHelper draws a 1-pixel line shaft).
  var kShaftRadius_m = 0.006, kHeadRadius_m = 0.016, kHeadLength_m = 0.04;
  var shaftGeometry = new THREE.CylinderBufferGeometry(kShaftRadius_m, kShaftRadius_m, 1, 10).translate(0, 0.5, 0);
  var headGeometry = new THREE.ConeBufferGeometry(kHeadRadius_m, kHeadLength_m, 14).translate(0, -kHeadLength_m / 2, 0);
  function makeArrow(colour, onTop) {
    var m = new THREE.MeshLambertMaterial({ color: colour, depthTest: !onTop });
    var g = new THREE.Group();
    g.add(new THREE.Mesh(shaftGeometry, m));
    g.add(new THREE.Mesh(headGeometry, m));
    // Drawn over the robot when onTop (a push acts inside the body).
    if (onTop) g.children.forEach(function (o) { o.renderOrder = 10; });
    return g;
  }
  function arrows(group, colour) {
    return kLegs.map(function () {
      var a = makeArrow(colour, false);
      group.add(a);
      return a;
    });
  }
  function markers(group, geometry, colour, wire) {
    return kLegs.map(function () {
      var m = new THREE.Mesh(geometry, new THREE.MeshBasicMaterial({ color: colour, wireframe: !!wire }));
      group.add(m);
      return m;
    });
  }
  var footR = robot.foot_radius_m || 0.02;
  var gForces = overlay('forces', 'ground forces', has('FR_fz_N') && has('FR_foot_x_m'), true, 'the log has no ground forces');
  var gMpc = overlay('mpc', 'MPC forces', has('FR_f_mpc_z_N'), false, 'the log has no MPC forces (not a locomotion run)');
  var gContacts = overlay('contacts', 'contacts', has('FR_contact_bool'), true, 'the log has no contacts');
  var gFootholds = overlay('footholds', 'footholds', has('FR_foothold_x_m'), true, 'the log has no footholds (not a locomotion run)');
  var gSwing = overlay('swing', 'swing references', has('FR_foot_ref_x_m'), true, 'the log has no swing references (not a locomotion run)');
  var gPushes = overlay('pushes', 'push arrows', SCENE.pushes.length > 0, true, 'this run has no pushes');
  var forceArrows = gForces && arrows(gForces, 0xd62728);
  var mpcArrows = gMpc && arrows(gMpc, 0x1f77b4);
  var contactMarks = gContacts && markers(gContacts, new THREE.SphereBufferGeometry(footR * 1.25, 16, 10), 0x2ca02c, true);
  var footholdMarks = gFootholds && markers(gFootholds, new THREE.CircleBufferGeometry(0.04, 24), 0xff7f0e);
  var swingMarks = gSwing && markers(gSwing, new THREE.SphereBufferGeometry(footR * 1.5, 12, 8), 0x9467bd, true);
  var pushArrows = gPushes && SCENE.pushes.map(function () {
    var a = makeArrow(0xe377c2, true);
    gPushes.add(a);
    return a;
  });
  var yAxis = new THREE.Vector3(0, 1, 0);
  function setArrow(a, origin, f, scale) {
    var len = f.length() * scale;
    a.visible = len > 1e-3;
    if (!a.visible) return;
    a.position.copy(origin);
    a.quaternion.setFromUnitVectors(yAxis, f.clone().normalize());
    var head = Math.min(kHeadLength_m, 0.4 * len);
    a.children[0].scale.set(1, len - head, 1);
    a.children[1].scale.set(head / kHeadLength_m, head / kHeadLength_m, head / kHeadLength_m);
    a.children[1].position.set(0, len, 0);
  }
  function poseOverlays(t, s) {
    kLegs.forEach(function (leg, k) {
      var foot = vec(leg + '_foot_', '_m', s);
      var swing = has(leg + '_stance_bool') ? !flag(leg + '_stance_bool', s) : false;
      var ground = foot && foot.clone().setZ(foot.z - footR);
      if (forceArrows) setArrow(forceArrows[k], ground, vec(leg + '_f', '_N', s), kForceScale_m_per_N);
      if (mpcArrows) setArrow(mpcArrows[k], ground, vec(leg + '_f_mpc_', '_N', s), kForceScale_m_per_N);
      if (contactMarks) {
        contactMarks[k].visible = flag(leg + '_contact_bool', s);
        contactMarks[k].position.copy(foot);
      }
      if (footholdMarks) {
        footholdMarks[k].visible = swing;
        footholdMarks[k].position.copy(vec(leg + '_foothold_', '_m', s)).setZ(value(leg + '_foothold_z_m', s) - footR + kMarkerLift_m);
      }
      if (swingMarks) {
        swingMarks[k].visible = swing;
        swingMarks[k].position.copy(vec(leg + '_foot_ref_', '_m', s));
      }
    });
    if (pushArrows) {
      var base = linkObjects[0].matrix;
      SCENE.pushes.forEach(function (p, k) {
        var on = t >= p.t_s && t < p.t_s + p.duration_s;
        pushArrows[k].visible = on;
        if (!on) return;
        var at = new THREE.Vector3(p.point_B_m[0], p.point_B_m[1], p.point_B_m[2]).applyMatrix4(base);
        var f = new THREE.Vector3(p.force_N[0], p.force_N[1], p.force_N[2]);
        var len = f.length() * kPushScale_m_per_N;
        // The arrow ends at the point pushed.
        setArrow(pushArrows[k], at.clone().sub(f.clone().normalize().multiplyScalar(len)), f, kPushScale_m_per_N);
      });
    }
  }

  // --- Renderer, camera, controls.
  var viewport = document.getElementById('viewport');
  var width = Math.max(320, Math.min(viewport.clientWidth || 960, 1280));
  var height = Math.round(width * kCanvasAspect);
  var renderer = new THREE.WebGLRenderer({ antialias: true, preserveDrawingBuffer: true });  // readPixels after render
  renderer.setPixelRatio(1);
  renderer.setSize(width, height);
  viewport.appendChild(renderer.domElement);
  var camera = new THREE.PerspectiveCamera(40, width / height, 0.02, 200);
  camera.up.set(0, 0, 1);
  var controls = new THREE.OrbitControls(camera, renderer.domElement);
  var basePrev = new THREE.Vector3(ch.base_x_m[0], ch.base_y_m[0], ch.base_z_m[0]);
  controls.target.copy(basePrev);
  camera.position.copy(basePrev).add(new THREE.Vector3(0.9, -1.6, 0.55));  // front-left, a little above
  controls.update();

  // --- State and controls.
  var ui = {
    play: document.getElementById('play'), slider: document.getElementById('slider'),
    speed: document.getElementById('speed'), follow: document.getElementById('follow'),
    time: document.getElementById('time-display'), toggles: document.getElementById('toggles'),
    back: document.getElementById('step-back'), forward: document.getElementById('step-forward')
  };
  var state = { t: t0, playing: false, last: null };
  ui.slider.max = String(kSliderSteps);
  function render() { renderer.render(scene, camera); }
  function setTime(t, fromSlider) {
    state.t = Math.min(Math.max(t, t0), t1);
    var s = sampleAt(state.t);
    poseRobot(s);
    poseOverlays(state.t, s);
    var base = new THREE.Vector3().setFromMatrixPosition(linkObjects[0].matrix);
    if (ui.follow.checked) {
      var d = base.clone().sub(basePrev);
      camera.position.add(d);
      controls.target.add(d);
      controls.update();
    }
    basePrev.copy(base);
    if (!fromSlider) ui.slider.value = String(Math.round((state.t - t0) / (t1 - t0 || 1) * kSliderSteps));
    ui.time.textContent = 't = ' + state.t.toFixed(3) + ' s (row ' + (s.i + 1) + ' of ' + rows + ', log ' + LOG.rate_hz + ' Hz)';
    render();
  }
  function setPlaying(on) {
    state.playing = on && state.t < t1;
    state.last = null;
    ui.play.textContent = state.playing ? 'Pause' : 'Play';
    if (state.playing) requestAnimationFrame(tick);
  }
  function tick(now) {
    if (!state.playing) return;
    if (state.last !== null) setTime(state.t + (now - state.last) / 1000 * Number(ui.speed.value));
    state.last = now;
    if (state.t >= t1) { setPlaying(false); return; }
    requestAnimationFrame(tick);
  }
  function stepRow(dir) {
    setPlaying(false);
    var s = sampleAt(state.t);
    var i = dir > 0 ? Math.min(s.i + 1, rows - 1) : (s.a > 0 ? s.i : Math.max(s.i - 1, 0));
    setTime(times[i]);
  }
  ui.play.addEventListener('click', function () { if (state.t >= t1) setTime(t0); setPlaying(!state.playing); });
  ui.back.addEventListener('click', function () { stepRow(-1); });
  ui.forward.addEventListener('click', function () { stepRow(1); });
  ui.slider.addEventListener('input', function () { setTime(t0 + Number(ui.slider.value) / kSliderSteps * (t1 - t0), true); });
  controls.addEventListener('change', function () { if (!state.playing) render(); });
  Object.keys(overlays).forEach(function (key) {
    var label = document.createElement('label');
    var box = document.createElement('input');
    box.type = 'checkbox';
    box.id = 'overlay-' + key;
    box.checked = overlays[key].group.visible;
    box.addEventListener('change', function () { overlays[key].group.visible = box.checked; render(); });
    label.appendChild(box);
    label.appendChild(document.createTextNode(' ' + overlays[key].label));
    ui.toggles.appendChild(label);
  });
  // Events as marks under the slider; a click jumps there.
  var strip = document.getElementById('events-strip');
  SCENE.events.forEach(function (e) {
    var mark = document.createElement('span');
    mark.className = 'mark event-' + e.kind;
    mark.style.left = (100 * (e.t_s - t0) / (t1 - t0 || 1)) + '%';
    mark.title = e.t_s.toFixed(3) + ' s: ' + e.text;
    mark.addEventListener('click', function () { setPlaying(false); setTime(e.t_s); });
    strip.appendChild(mark);
  });
  document.querySelectorAll('#timeline tr[data-t]').forEach(function (row) {
    row.addEventListener('click', function () { setPlaying(false); setTime(Number(row.dataset.t)); });
  });
  notes.push('The replay interpolates between log rows, ' + (1000 / LOG.rate_hz).toFixed(1) + ' ms apart (log.rate_hz = ' +
    LOG.rate_hz + '): motion faster than that is not shown.');
  document.getElementById('replay-note').textContent = notes.join(' ');

  // --- Self-check for the browser tests.
  function pixels() {
    var gl = renderer.getContext();
    var buf = new Uint8Array(width * height * 4);
    gl.readPixels(0, 0, width, height, gl.RGBA, gl.UNSIGNED_BYTE, buf);
    var sky = new THREE.Color(kSkyColour), covered = 0, hash = 0;
    for (var p = 0; p < buf.length; p += 4) {
      if (Math.abs(buf[p] - sky.r * 255) > kBlankTolerance || Math.abs(buf[p + 1] - sky.g * 255) > kBlankTolerance ||
          Math.abs(buf[p + 2] - sky.b * 255) > kBlankTolerance) ++covered;
      hash = (hash * 31 + buf[p] + 7 * buf[p + 1] + 13 * buf[p + 2]) >>> 0;
    }
    return { covered_fraction: covered / (width * height), hash: hash };
  }
  function displayedPose() {
    var m = linkObjects[0].matrix, p = new THREE.Vector3(), q = new THREE.Quaternion(), sc = new THREE.Vector3();
    m.decompose(p, q, sc);
    var e = new THREE.Euler().setFromQuaternion(q, 'ZYX');
    var feet = {};
    kLegs.forEach(function (leg) {
      var l = linkIndex(robot.feet[leg]);
      if (l >= 0) feet[leg] = new THREE.Vector3().setFromMatrixPosition(linkObjects[l].matrix).toArray();
    });
    return { t: state.t, base_p_m: p.toArray(), base_rpy_rad: [e.x, e.y, e.z], feet_m: feet };
  }
  function hashParams() {
    var out = {};
    window.location.hash.replace(/^#/, '').split('&').forEach(function (kv) {
      var i = kv.indexOf('=');
      if (i > 0) out[kv.slice(0, i)] = decodeURIComponent(kv.slice(i + 1));
    });
    return out;
  }
  var params = hashParams();
  var startTimes = params.t ? params.t.split(',').map(Number) : [t0];
  var check = { rows: rows, rate_hz: LOG.rate_hz, t_range_s: [t0, t1], overlays: Object.keys(overlays), poses: [] };
  startTimes.slice().reverse().forEach(function (t) { setTime(t); check.poses.unshift(displayedPose()); });
  var firstFrameMs = performance.now();
  check.canvas = pixels();
  if (params.test) {
    // The slider: a value sets the time and poses the robot there.
    var before = displayedPose();
    ui.slider.value = String(Math.round(kSliderSteps * 0.75));
    ui.slider.dispatchEvent(new Event('input'));
    check.slider = { value: Number(ui.slider.value), t: state.t, expected_t: t0 + 0.75 * (t1 - t0),
      pose_before: before, pose_after: displayedPose() };
    // Step by frame: one log row on.
    var row = sampleAt(state.t).i;
    ui.forward.click();
    check.step = { row_before: row, row_after: sampleAt(state.t).i, t: state.t };
    // Each overlay toggle: its group hides, the picture changes; then back.
    setTime(startTimes[0]);
    check.toggles = {};
    Object.keys(overlays).forEach(function (key) {
      var box = document.getElementById('overlay-' + key);
      var r = { visible_before: overlays[key].group.visible, hash_before: pixels().hash };
      box.click();
      r.visible_after = overlays[key].group.visible;
      r.hash_after = pixels().hash;
      box.click();
      r.restored = overlays[key].group.visible === r.visible_before;
      check.toggles[key] = r;
    });
    // Play: time advances under requestAnimationFrame (virtual time in headless runs).
    check.play_started = (function () { setPlaying(true); return state.playing; })();
    setPlaying(false);
  }
  check.errors = window.QUADSIM_ERRORS || [];
  // Since navigation start: when replay.js began, when the first frame was drawn, and now.
  check.timing_ms = { replay_start: startMs, first_frame: firstFrameMs, ready: performance.now() };
  check.ready = true;
  document.getElementById('quadsim-test').textContent = JSON.stringify(check);
})();
