// The batch report's 3D viewer: opens an object's overlay (input grey, added
// surface orange) in a dialog. Classic script, no network and no modules, so
// that index.html works opened from disk (file://) as well as from a server.
// The models come as scripts too (viewer/models/NAME.js calls chrepairModel),
// because a page opened from disk may not fetch files.
(function () {
  "use strict";
  var T = window.CHREPAIR_THREE;
  var waiting = {};
  var state = null;

  window.chrepairModel = function (name, base64) {
    var bin = atob(base64);
    var bytes = new Uint8Array(bin.length);
    for (var i = 0; i < bin.length; i++) bytes[i] = bin.charCodeAt(i);
    if (waiting[name]) waiting[name].resolve(bytes.buffer);
  };

  function loadModel(name, src) {
    return new Promise(function (resolve, reject) {
      waiting[name] = { resolve: resolve };
      var s = document.createElement("script");
      s.src = src;
      s.onerror = function () { reject(new Error("cannot load " + src)); };
      document.head.appendChild(s);
    });
  }

  function setup() {
    var canvas = document.getElementById("viewer-canvas");
    var renderer = new T.THREE.WebGLRenderer({ canvas: canvas, antialias: true, preserveDrawingBuffer: true });
    renderer.setPixelRatio(1);
    var scene = new T.THREE.Scene();
    scene.background = new T.THREE.Color(0xffffff);
    scene.add(new T.THREE.HemisphereLight(0xffffff, 0x666666, 2.0));
    var sun = new T.THREE.DirectionalLight(0xffffff, 1.5);
    scene.add(sun);
    var camera = new T.THREE.PerspectiveCamera(35, 1, 1e-4, 1e4);
    var controls = new T.OrbitControls(camera, canvas);
    state = { renderer: renderer, scene: scene, camera: camera, controls: controls, sun: sun, model: null };
    function frame() {
      if (!state.open) return;
      var w = canvas.clientWidth, h = canvas.clientHeight;
      if (canvas.width !== w || canvas.height !== h) {
        renderer.setSize(w, h, false);
        camera.aspect = w / Math.max(h, 1);
        camera.updateProjectionMatrix();
      }
      controls.update();
      sun.position.copy(camera.position);
      renderer.render(scene, camera);
      requestAnimationFrame(frame);
    }
    state.frame = frame;
  }

  function show(gltf, title) {
    if (state.model) state.scene.remove(state.model);
    var model = gltf.scene;
    state.scene.add(model);
    state.model = model;
    var box = new T.THREE.Box3().setFromObject(model);
    var center = box.getCenter(new T.THREE.Vector3());
    var radius = box.getSize(new T.THREE.Vector3()).length() / 2 || 1;
    var cam = state.camera;
    cam.near = radius / 100;
    cam.far = radius * 100;
    // glTF's convention: +y up, the viewer in front (+z)
    cam.position.set(center.x + 0.8 * radius, center.y + 0.8 * radius, center.z + 3.0 * radius);
    cam.up.set(0, 1, 0);
    cam.updateProjectionMatrix();
    state.controls.target.copy(center);
    document.getElementById("viewer-title").textContent = title;
    document.getElementById("viewer-status").textContent = "drag to turn, scroll to zoom";
    document.body.dataset.viewer = "drawn";
  }

  window.chrepairOpen = function (name, src, title) {
    var dialog = document.getElementById("viewer");
    document.body.dataset.viewer = "loading";
    document.getElementById("viewer-status").textContent = "loading " + name + "...";
    dialog.showModal();
    if (!state) setup();
    state.open = true;
    requestAnimationFrame(state.frame);
    loadModel(name, src).then(function (buffer) {
      new T.GLTFLoader().parse(buffer, "", function (gltf) { show(gltf, title); }, function (err) {
        document.getElementById("viewer-status").textContent = "cannot read the model: " + err;
        document.body.dataset.viewer = "error";
      });
    }, function (err) {
      document.getElementById("viewer-status").textContent = String(err);
      document.body.dataset.viewer = "error";
    });
  };

  window.chrepairClose = function () {
    if (state) state.open = false;
    document.getElementById("viewer").close();
  };
})();
