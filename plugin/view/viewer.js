// The soro run viewer (docs/viewer.md): embedded by `soro view` into one HTML page with three.js
// (Debian's libjs-three r111) and the run's recording (plugin/view/Page.h). Classic script, no
// module, nothing fetched: the page opens from file://.
//
// URL parameters (for a fixed view, e.g. the browser tests):
//   frame=K            show frame K (0-based, of the page's frames) and do not play
//   play=0|1           start playing (default 1 unless frame is given)
//   speed=S            playback speed (simulated s per wall s; default 1)
//   color=none|displacement|vonMises
//   camera=px,py,pz,tx,ty,tz   camera position and target (mm); fov=DEG (vertical, default 40)
//   only=surface       draw the soft bodies' surfaces only (opaque, one flat colour), no overlay
//   ui=0               no controls; bg=RRGGBB background (default 1d232b)
//   measure=SECONDS    play and count the frames drawn in that time (wall clock): data-fps
// State written into #soro-status for the tests (--dump-dom): data-ready, data-frames,
// data-frame, data-time, data-load-ms, data-fps, data-errors; its text is the clock.
(function () {
    'use strict';
    var errors = (window.soroErrors || []).slice();  // from the page's first script (Page.cpp)
    var statusElement = null;
    function noteError(text) {
        errors.push(String(text));
        if (statusElement) statusElement.setAttribute('data-errors', String(errors.length));
    }
    window.addEventListener('error', function (e) { noteError(e.message); });
    window.addEventListener('unhandledrejection', function (e) { noteError(e.reason); });
    var consoleError = console.error.bind(console);
    console.error = function () { noteError(Array.prototype.join.call(arguments, ' ')); consoleError.apply(null, arguments); };

    // ---- Parameters ----
    var params = new URLSearchParams(window.location.search);
    function numberParam(name, fallback) {
        var v = params.get(name);
        return v === null || v === '' || isNaN(Number(v)) ? fallback : Number(v);
    }
    var onlySurface = params.get('only') === 'surface';
    var showUi = params.get('ui') !== '0' && !onlySurface;
    var background = /^[0-9a-fA-F]{6}$/.test(params.get('bg') || '') ? parseInt(params.get('bg'), 16) : 0x1d232b;

    // The state for the tests, from the start (a failed decoding shows in data-errors).
    statusElement = document.createElement('div');
    statusElement.id = 'soro-status';
    statusElement.setAttribute('data-errors', String(errors.length));
    document.body.appendChild(statusElement);

    // ---- Data ----
    // A block of the page (Page.cpp, encodeBlock): base64 of the deflated bytes grouped by rank,
    // each value XORed with the previous frame's. Resolves to a Float32Array (4-byte values) or
    // a Uint8Array.
    function decodeBlock(id) {
        var element = document.getElementById(id);
        var frames = Number(element.dataset.frames), width = Number(element.dataset.width), valueBytes = Number(element.dataset.bytes);
        var text = element.textContent, packed;
        if (typeof Uint8Array.fromBase64 === 'function') packed = Uint8Array.fromBase64(text);  // native, fast
        else {
            var binary = atob(text);
            packed = new Uint8Array(binary.length);
            for (var i = 0; i < binary.length; ++i) packed[i] = binary.charCodeAt(i);
        }
        var stream = new Blob([packed]).stream().pipeThrough(new DecompressionStream('deflate'));
        return new Response(stream).arrayBuffer().then(function (buffer) {
            var planes = new Uint8Array(buffer), count = frames * width;
            if (planes.length !== count * valueBytes) throw new Error(id + ': ' + planes.length + ' bytes, expected ' + count * valueBytes);
            var values;
            if (valueBytes === 4) {
                // Bytes of rank 0 (least significant) to 3, one plane each: one value per read of four.
                values = new Uint32Array(count);
                var p0 = planes.subarray(0, count), p1 = planes.subarray(count, 2 * count),
                    p2 = planes.subarray(2 * count, 3 * count), p3 = planes.subarray(3 * count, 4 * count);
                for (var j = 0; j < count; ++j) values[j] = (p0[j] | (p1[j] << 8) | (p2[j] << 16) | (p3[j] << 24)) >>> 0;
            } else {
                values = planes;
            }
            for (var k = 1; k < frames; ++k) {
                var row = k * width, previous = row - width;
                for (var n = 0; n < width; ++n) values[row + n] ^= values[previous + n];
            }
            return valueBytes === 4 ? new Float32Array(values.buffer) : values;
        });
    }
    var startMs = performance.now();  // the page's HTML and three.js parsed
    var meta = JSON.parse(document.getElementById('soro-meta').textContent);
    var ids = ['soro-times', 'soro-rest'];
    meta.bodies.forEach(function (b, i) { ids.push('soro-positions-' + i, 'soro-stress-' + i); });
    Promise.all(ids.map(decodeBlock)).then(function (blocks) { start(meta, blocks); }).catch(function (e) {
        noteError('the recording could not be decoded: ' + (e && e.message ? e.message : e));
        consoleError(e);
    });

    // The viewer, once the data is decoded.
    function start(meta, blocks) {
        var times = blocks[0];
        var frameCount = meta.frames;
        var rest = blocks[1];
        var restFloats = meta.restFloats;
        var bodies = meta.bodies.map(function (b, i) {
            return {
                name: b.name, nodes: b.nodes.length, rest: new Float32Array(b.rest), triangles: new Uint32Array(b.triangles),
                positions: blocks[2 + 2 * i], stress: blocks[3 + 2 * i], stressMax: meta.stressMax[i],
                hasStress: b.vonMises
            };
        });
        var decodedMs = performance.now();

        // ---- Scene ----
        var up = new THREE.Vector3(meta.up[0], meta.up[1], meta.up[2]);
        THREE.Object3D.DefaultUp.copy(up);
        // Antialiasing, unless WebGL runs in software (SwiftShader, e.g. headless Chromium without a
        // GPU), where multisampling costs about half the frame rate; aa=0|1 decides.
        function isSoftwareWebGL() {
            var gl = document.createElement('canvas').getContext('webgl');
            var info = gl && gl.getExtension('WEBGL_debug_renderer_info');
            var name = info ? String(gl.getParameter(info.UNMASKED_RENDERER_WEBGL)) : '';
            if (gl && gl.getExtension('WEBGL_lose_context')) gl.getExtension('WEBGL_lose_context').loseContext();
            return /SwiftShader|llvmpipe|software/i.test(name);
        }
        var antialias = params.has('aa') ? params.get('aa') !== '0' : !isSoftwareWebGL();
        var renderer = new THREE.WebGLRenderer({ antialias: antialias });
        renderer.setPixelRatio(window.devicePixelRatio || 1);
        renderer.setSize(window.innerWidth, window.innerHeight);
        renderer.setClearColor(background, 1);
        document.body.appendChild(renderer.domElement);
        var scene = new THREE.Scene();
        // A headlight: ambient plus a directional light from the camera. The soft bodies are lit with
        // the same two terms on the CPU (colorBody) and drawn unlit, see there.
        var ambientIntensity = 0.45, diffuseIntensity = 0.65;
        scene.add(new THREE.AmbientLight(0xffffff, ambientIntensity));
        var light = new THREE.DirectionalLight(0xffffff, diffuseIntensity);
        scene.add(light, light.target);
        var camera = new THREE.PerspectiveCamera(numberParam('fov', 40), window.innerWidth / window.innerHeight, 1, 1e5);
        camera.up.copy(up);

        // Bounds of the soft bodies at the first frame (rest when there is none).
        var box = new THREE.Box3();
        bodies.forEach(function (b) {
            for (var i = 0; i < b.nodes; ++i) box.expandByPoint(new THREE.Vector3(b.positions[3 * i], b.positions[3 * i + 1], b.positions[3 * i + 2]));
        });
        if (box.isEmpty()) box.set(new THREE.Vector3(-100, -100, -100), new THREE.Vector3(100, 100, 100));
        var center = box.getCenter(new THREE.Vector3());
        var radius = Math.max(1, box.getSize(new THREE.Vector3()).length() / 2);

        // Camera: the parameter, or from the side and a little above, the whole robot in view.
        var target = center.clone();
        var cameraParam = (params.get('camera') || '').split(',').map(Number);
        if (cameraParam.length === 6 && cameraParam.every(isFinite)) {
            camera.position.set(cameraParam[0], cameraParam[1], cameraParam[2]);
            target.set(cameraParam[3], cameraParam[4], cameraParam[5]);
        } else {
            var e1 = Math.abs(up.z) > 0.9 ? new THREE.Vector3(1, 0, 0) : new THREE.Vector3(0, 0, 1);
            e1.sub(up.clone().multiplyScalar(e1.dot(up))).normalize();
            var e2 = new THREE.Vector3().crossVectors(up, e1);
            var direction = e1.multiplyScalar(0.55).add(e2.multiplyScalar(-0.8)).add(up.clone().multiplyScalar(0.45)).normalize();
            // The bounding sphere fits the narrower of the two fields of view.
            var halfFov = THREE.Math.degToRad(camera.fov / 2);
            var narrower = Math.min(halfFov, Math.atan(Math.tan(halfFov) * camera.aspect));
            var distance = 1.15 * radius / Math.sin(narrower);  // a margin for the panel
            camera.position.copy(center).add(direction.multiplyScalar(distance));
        }
        camera.near = Math.max(0.1, radius / 100);
        camera.far = camera.position.distanceTo(target) + 50 * radius;
        camera.lookAt(target);
        camera.updateProjectionMatrix();
        var controls = new THREE.OrbitControls(camera, renderer.domElement);
        controls.target.copy(target);
        controls.update();

        // Soft bodies: one mesh each; the largest opaque, the others translucent (the paper scenes'
        // observer over the plant it models). Front faces only: the surface is closed and outward
        // (calcTetSurface), so the back faces are hidden or, translucent, would double the blending.
        var largest = 0;
        bodies.forEach(function (b, i) { if (b.nodes > bodies[largest].nodes) largest = i; });
        var bodyColors = [0xd9a08b, 0x7fb3d5, 0xa3d9a0, 0xd5c17f];
        bodies.forEach(function (b, i) {
            var geometry = new THREE.BufferGeometry();
            b.position = new THREE.BufferAttribute(new Float32Array(3 * b.nodes), 3);
            b.color = new THREE.BufferAttribute(new Float32Array(3 * b.nodes), 3);
            geometry.setAttribute('position', b.position);
            geometry.setAttribute('color', b.color);
            geometry.setIndex(new THREE.BufferAttribute(b.triangles, 1));
            var translucent = !onlySurface && bodies.length > 1 && i !== largest;
            b.material = onlySurface ? new THREE.MeshBasicMaterial({ color: 0xffffff, side: THREE.FrontSide })
                : new THREE.MeshBasicMaterial({
                    vertexColors: THREE.VertexColors, side: THREE.FrontSide, transparent: translucent,
                    opacity: translucent ? 0.3 : 1, depthWrite: !translucent
                });
            b.normals = new Float32Array(3 * b.nodes);
            b.baseColor = new THREE.Color(bodyColors[i % bodyColors.length]);
            b.mesh = new THREE.Mesh(geometry, b.material);
            b.mesh.frustumCulled = false;  // always in view: no bounding sphere to recompute per frame
            b.geometry = geometry;
            scene.add(b.mesh);
            // Largest displacement of the run, for the colour bar.
            b.displacementMax = 0;
            for (var k = 0; k < frameCount; ++k) {
                var base = 3 * b.nodes * k;
                for (var n = 0; n < b.nodes; ++n) {
                    var dx = b.positions[base + 3 * n] - b.rest[3 * n], dy = b.positions[base + 3 * n + 1] - b.rest[3 * n + 1],
                        dz = b.positions[base + 3 * n + 2] - b.rest[3 * n + 2];
                    var d = dx * dx + dy * dy + dz * dz;
                    if (d > b.displacementMax) b.displacementMax = d;
                }
            }
            b.displacementMax = Math.sqrt(b.displacementMax);
        });

        // The other channels: offsets into a frame's rest floats.
        var offset = 0;
        var overlay = new THREE.Group();
        scene.add(overlay);
        var pointSize = radius / 40;
        function makeLine(points, color) {
            var geometry = new THREE.BufferGeometry();
            var attribute = new THREE.BufferAttribute(new Float32Array(3 * points), 3);
            geometry.setAttribute('position', attribute);
            // Drawn over the robot (no depth test): cables run inside it, the measured trajectory on its top.
            var line = new THREE.Line(geometry, new THREE.LineBasicMaterial({ color: color, depthTest: false, transparent: true }));
            line.frustumCulled = false;
            line.renderOrder = 2;
            overlay.add(line);
            return { line: line, attribute: attribute, geometry: geometry };
        }
        function makeSphere(r, color, onTop) {
            var mesh = new THREE.Mesh(new THREE.SphereBufferGeometry(r, 16, 12),
                                      new THREE.MeshLambertMaterial({ color: color, depthTest: !onTop, transparent: !!onTop }));
            if (onTop) mesh.renderOrder = 3;
            overlay.add(mesh);
            return mesh;
        }
        var cables = meta.cables.map(function (c) {
            var item = makeLine(c.points, 0xffb000);
            item.offset = offset; item.points = c.points; offset += 3 * c.points;
            return item;
        });
        var effectors = meta.effectors.map(function (e) {
            var item = { offset: offset, points: e.points, spheres: [] };
            for (var i = 0; i < e.points; ++i) item.spheres.push(makeSphere(pointSize, 0x3fa7ff, true));
            offset += 3 * e.points;
            return item;
        });
        var goals = meta.goals.map(function (g) {
            var item = { offset: offset, points: g.points, goalSpheres: [], trails: [] };
            for (var i = 0; i < g.points; ++i) {
                var s = makeSphere(pointSize * 1.3, 0x40e070, true);
                s.material.opacity = 0.7;
                item.goalSpheres.push(s);
                // The measured trajectory: every frame's measurement, drawn up to the current frame.
                var trail = makeLine(frameCount, 0xff4f7f);
                var count = 0, firstMeasured = [];
                for (var k = 0; k < frameCount; ++k) {
                    var m = k * restFloats + offset + 3 * g.points + 3 * i;
                    if (isFinite(rest[m])) {
                        trail.attribute.array.set([rest[m], rest[m + 1], rest[m + 2]], 3 * count);
                        ++count;
                    }
                    firstMeasured.push(count);
                }
                trail.countAt = firstMeasured;
                trail.attribute.needsUpdate = true;
                item.trails.push(trail);
            }
            offset += 6 * g.points;
            return item;
        });
        var balls = meta.balls.map(function (b) {
            var item = makeLine(2, 0xcccccc);
            item.sphere = makeSphere(b.radius, 0xb0b8c0);
            item.offset = offset; offset += 6;
            return item;
        });
        // Rigid bodies: their shape (a sphere, a box, a cylinder along the body's z), else a small
        // sphere, with the body's axes.
        var rigidScale = radius;
        if (bodies.length === 0 && meta.rigidBodies.length > 0) {
            // No soft body: the view from the bodies' first positions and sizes.
            box.makeEmpty();
            meta.rigidBodies.forEach(function (r, i) {
                var o = offset + 7 * i;
                var extent = Math.max(r.radius || 0, (r.height || 0) / 2, Math.max.apply(null, r.size || [0]) / 2, 10);
                box.expandByPoint(new THREE.Vector3(rest[o] - extent, rest[o + 1] - extent, rest[o + 2] - extent));
                box.expandByPoint(new THREE.Vector3(rest[o] + extent, rest[o + 1] + extent, rest[o + 2] + extent));
            });
            rigidScale = box.getSize(new THREE.Vector3()).length() / 2;
            if (!(cameraParam.length === 6 && cameraParam.every(isFinite))) {
                var c = box.getCenter(new THREE.Vector3());
                camera.position.sub(target).setLength(2.8 * rigidScale).add(c);
                target.copy(c);
                camera.near = rigidScale / 100;
                camera.far = 100 * rigidScale;
                camera.lookAt(target);
                camera.updateProjectionMatrix();
                controls.target.copy(target);
                controls.update();
            }
        }
        var rigidBodies = meta.rigidBodies.map(function (r) {
            var geometry;
            if (r.shape === 'sphere' && r.radius > 0) geometry = new THREE.SphereBufferGeometry(r.radius, 24, 16);
            else if (r.shape === 'box' && r.size) geometry = new THREE.BoxBufferGeometry(r.size[0], r.size[1], r.size[2]);
            else if (r.shape === 'cylinder' && r.radius > 0) geometry = new THREE.CylinderBufferGeometry(r.radius, r.radius, r.height, 24).rotateX(Math.PI / 2);
            else geometry = new THREE.SphereBufferGeometry(rigidScale / 15, 16, 12);
            var mesh = new THREE.Mesh(geometry, new THREE.MeshLambertMaterial({ color: 0xb0b8c0 }));
            overlay.add(mesh);
            var item = { sphere: mesh, offset: offset };
            item.sphere.add(new THREE.AxesHelper(rigidScale / 8));
            offset += 7;
            return item;
        });
        overlay.visible = !onlySurface;

        // ---- Colours ----
        // A perceptual ramp (dark blue, teal, yellow), 256 entries, for the vertices and the colour bar.
        var ramp = [[0.19, 0.07, 0.42], [0.13, 0.36, 0.55], [0.13, 0.57, 0.55], [0.36, 0.78, 0.39], [0.99, 0.91, 0.15]];
        function rampColor(t, out) {
            t = Math.min(1, Math.max(0, t)) * (ramp.length - 1);
            var i = Math.min(ramp.length - 2, Math.floor(t)), f = t - i;
            out[0] = ramp[i][0] + f * (ramp[i + 1][0] - ramp[i][0]);
            out[1] = ramp[i][1] + f * (ramp[i + 1][1] - ramp[i][1]);
            out[2] = ramp[i][2] + f * (ramp[i + 1][2] - ramp[i][2]);
            return out;
        }
        var colorMode = ['none', 'displacement', 'vonMises'].indexOf(params.get('color')) >= 0 ? params.get('color') : 'displacement';
        var rgb = [0, 0, 0];
        // Vertex normals of frame k: the sum of the adjacent triangles' area-weighted normals.
        function calcNormals(b, k) {
            var p = b.positions, base = 3 * b.nodes * k, t = b.triangles, out = b.normals;
            out.fill(0);
            for (var f = 0; f < t.length; f += 3) {
                var i = 3 * t[f], j = 3 * t[f + 1], l = 3 * t[f + 2];
                var ax = p[base + j] - p[base + i], ay = p[base + j + 1] - p[base + i + 1], az = p[base + j + 2] - p[base + i + 2];
                var bx = p[base + l] - p[base + i], by = p[base + l + 1] - p[base + i + 1], bz = p[base + l + 2] - p[base + i + 2];
                var nx = ay * bz - az * by, ny = az * bx - ax * bz, nz = ax * by - ay * bx;
                out[i] += nx; out[i + 1] += ny; out[i + 2] += nz;
                out[j] += nx; out[j + 1] += ny; out[j + 2] += nz;
                out[l] += nx; out[l + 1] += ny; out[l + 2] += nz;
            }
        }
        // The colour of each node (displacement, stress or the body's own), lit by the headlight per
        // vertex as MeshLambertMaterial does (Gouraud): colour × (ambient + diffuse |n·l|), |n·l| for
        // both sides. Lit here, the bodies draw with an unlit material: in software WebGL (SwiftShader,
        // no GPU) the lit shader was about a sixth of a frame's time at 960×640.
        var headlight = new THREE.Vector3();
        function colorBody(b, k) {
            calcNormals(b, k);
            headlight.subVectors(camera.position, controls.target).normalize();
            var lx = headlight.x, ly = headlight.y, lz = headlight.z, normals = b.normals;
            var c = b.color.array, base = 3 * b.nodes * k;
            for (var n = 0; n < b.nodes; ++n) {
                if (colorMode === 'displacement' && b.displacementMax > 0) {
                    var dx = b.positions[base + 3 * n] - b.rest[3 * n], dy = b.positions[base + 3 * n + 1] - b.rest[3 * n + 1],
                        dz = b.positions[base + 3 * n + 2] - b.rest[3 * n + 2];
                    rampColor(Math.sqrt(dx * dx + dy * dy + dz * dz) / b.displacementMax, rgb);
                } else if (colorMode === 'vonMises' && b.hasStress) {
                    rampColor(b.stress[b.nodes * k + n] / 255, rgb);
                } else {
                    rgb[0] = b.baseColor.r; rgb[1] = b.baseColor.g; rgb[2] = b.baseColor.b;
                }
                var nx = normals[3 * n], ny = normals[3 * n + 1], nz = normals[3 * n + 2];
                var length = Math.sqrt(nx * nx + ny * ny + nz * nz);
                var shade = ambientIntensity + (length > 0 ? diffuseIntensity * Math.abs(nx * lx + ny * ly + nz * lz) / length : 0);
                c[3 * n] = shade * rgb[0]; c[3 * n + 1] = shade * rgb[1]; c[3 * n + 2] = shade * rgb[2];
            }
            b.color.needsUpdate = true;
        }

        // ---- Frames ----
        var current = -1;
        function setVector(object, k, at) {
            var o = k * restFloats + at;
            object.position.set(rest[o], rest[o + 1], rest[o + 2]);
        }
        function showFrame(k) {
            k = Math.max(0, Math.min(frameCount - 1, k | 0));
            bodies.forEach(function (b) {
                b.position.array.set(b.positions.subarray(3 * b.nodes * k, 3 * b.nodes * (k + 1)));
                b.position.needsUpdate = true;
                if (!onlySurface) colorBody(b, k);
            });
            var base = k * restFloats;
            cables.forEach(function (c) {
                c.attribute.array.set(rest.subarray(base + c.offset, base + c.offset + 3 * c.points));
                c.attribute.needsUpdate = true;
            });
            effectors.forEach(function (e) {
                e.spheres.forEach(function (s, i) { setVector(s, k, e.offset + 3 * i); });
            });
            goals.forEach(function (g) {
                g.goalSpheres.forEach(function (s, i) {
                    setVector(s, k, g.offset + 3 * i);
                    s.visible = isFinite(s.position.x);
                });
                g.trails.forEach(function (t) { t.geometry.setDrawRange(0, t.countAt[k]); });
            });
            balls.forEach(function (b) {
                b.attribute.array.set(rest.subarray(base + b.offset, base + b.offset + 6));
                b.attribute.needsUpdate = true;
                setVector(b.sphere, k, b.offset + 3);
            });
            rigidBodies.forEach(function (r) {
                var o = base + r.offset;
                r.sphere.position.set(rest[o], rest[o + 1], rest[o + 2]);
                r.sphere.quaternion.set(rest[o + 4], rest[o + 5], rest[o + 6], rest[o + 3]);
            });
            current = k;
            updateClock();
        }

        // ---- Controls ----
        var playing = !params.has('frame') && params.get('play') !== '0';
        var speed = numberParam('speed', 1);
        var playTime = times[0];
        statusElement.setAttribute('data-frames', String(frameCount));
        var panel = document.createElement('div');
        panel.id = 'soro-panel';
        panel.innerHTML =
            '<div class="row"><button id="soro-play"></button>' +
            '<input id="soro-slider" type="range" min="0" step="1">' +
            '<select id="soro-speed" title="playback speed"><option>0.1</option><option>0.25</option><option>0.5</option>' +
            '<option selected>1</option><option>2</option><option>4</option><option>10</option></select>' +
            '<select id="soro-color" title="colour"><option value="none">plain</option><option value="displacement">displacement</option>' +
            '<option value="vonMises">von Mises</option></select></div>' +
            '<div class="row" id="soro-title"></div>';
        panel.insertBefore(statusElement, panel.firstChild);
        var colorBar = document.createElement('div');
        colorBar.id = 'soro-colorbar';
        colorBar.innerHTML = '<div id="soro-bar-max"></div><canvas id="soro-bar" width="16" height="160"></canvas><div id="soro-bar-min">0</div><div id="soro-bar-label"></div>';
        if (showUi) {
            document.body.appendChild(panel);
            document.body.appendChild(colorBar);
        } else {
            statusElement.style.display = 'none';
            document.body.appendChild(statusElement);
        }
        var slider = panel.querySelector('#soro-slider');
        slider.max = String(frameCount - 1);
        var playButton = panel.querySelector('#soro-play');
        var speedSelect = panel.querySelector('#soro-speed');
        var colorSelect = panel.querySelector('#soro-color');
        colorSelect.value = colorMode;
        if (!bodies.some(function (b) { return b.hasStress; })) colorSelect.querySelector('option[value="vonMises"]').disabled = true;
        Array.prototype.forEach.call(speedSelect.options, function (o) { if (Number(o.value) === speed) speedSelect.value = o.value; });
        panel.querySelector('#soro-title').textContent = meta.scene + ': ' + frameCount + ' frames' +
            (meta.stride > 1 ? ' (one every ' + meta.stride + ' samples, of ' + meta.recordedFrames + ')' : '') +
            (bodies.length ? ', ' + bodies.map(function (b, i) { return b.name + (bodies.length > 1 && i !== largest ? ' (translucent)' : ''); }).join(', ') : '') +
            (cables.length ? '; cables orange' : '') + (effectors.length ? ', effectors blue' : '') +
            (goals.length ? ', goal green, measured trajectory pink' : '');
        // The bar: the ramp, bottom to top.
        (function () {
            var canvas = colorBar.querySelector('#soro-bar'), context = canvas.getContext('2d');
            for (var y = 0; y < canvas.height; ++y) {
                rampColor(1 - y / (canvas.height - 1), rgb);
                context.fillStyle = 'rgb(' + Math.round(255 * rgb[0]) + ',' + Math.round(255 * rgb[1]) + ',' + Math.round(255 * rgb[2]) + ')';
                context.fillRect(0, y, canvas.width, 1);
            }
        })();
        function updateColorBar() {
            colorBar.style.display = colorMode === 'none' ? 'none' : '';
            var top = 0;
            bodies.forEach(function (b) { top = Math.max(top, colorMode === 'vonMises' ? b.stressMax : b.displacementMax); });
            colorBar.querySelector('#soro-bar-max').textContent = top.toPrecision(3);
            colorBar.querySelector('#soro-bar-label').textContent = colorMode === 'vonMises' ? 'von Mises (kPa)' : '|u| (mm)';
        }
        // The clock and slider: exact at every frame shown while paused or stepped; while playing,
        // redrawn at most every clockPeriodMs (as a video player's clock), since each change of the
        // panel is laid out, painted and blended over the canvas again (in software WebGL about a
        // tenth of a frame). data-frame and data-time are exact at every frame.
        var clockPeriodMs = 100, clockShownAt = -Infinity;
        function updateClock() {
            var t = times[current];
            statusElement.setAttribute('data-frame', String(current));
            statusElement.setAttribute('data-time', t.toFixed(6));
            var now = performance.now();
            if (playing && now - clockShownAt < clockPeriodMs) return;
            clockShownAt = playing ? now : -Infinity;
            statusElement.textContent = 't = ' + t.toFixed(3) + ' s   frame ' + (current + 1) + ' / ' + frameCount;
            slider.value = String(current);
            var label = playing ? 'pause' : 'play';
            if (playButton.textContent !== label) playButton.textContent = label;
        }
        playButton.addEventListener('click', function () {
            playing = !playing;
            if (playing && current === frameCount - 1) playTime = times[0];
            else playTime = times[current];
            updateClock();
        });
        slider.addEventListener('input', function () { playing = false; showFrame(Number(slider.value)); render(); playTime = times[current]; });
        speedSelect.addEventListener('change', function () { speed = Number(speedSelect.value); });
        colorSelect.addEventListener('change', function () { colorMode = colorSelect.value; updateColorBar(); showFrame(current); render(); });
        window.addEventListener('keydown', function (e) {
            if (e.key === ' ') { playButton.click(); e.preventDefault(); }
            if (e.key === 'ArrowRight') { playing = false; showFrame(current + 1); render(); playTime = times[current]; }
            if (e.key === 'ArrowLeft') { playing = false; showFrame(current - 1); render(); playTime = times[current]; }
        });
        window.addEventListener('resize', function () {
            camera.aspect = window.innerWidth / window.innerHeight;
            camera.updateProjectionMatrix();
            renderer.setSize(window.innerWidth, window.innerHeight);
            render();
        });

        // The frame shown at simulated time t: the last one at or before t.
        function frameAt(t) {
            var lo = 0, hi = frameCount - 1;
            while (lo < hi) {
                var mid = (lo + hi + 1) >> 1;
                if (times[mid] <= t + 1e-9) lo = mid; else hi = mid - 1;
            }
            return lo;
        }

        // ---- Loop ----
        var measureSeconds = numberParam('measure', 0);
        if (measureSeconds > 0) playing = true;
        var last = null, measureStart = null, drawn = 0, updateMs = 0;
        function render() {
            light.position.copy(camera.position);
            light.target.position.copy(controls.target);
            renderer.render(scene, camera);
        }
        // The camera moved: the headlight with it, so the bodies' shading.
        function cameraMoved() {
            if (!onlySurface) bodies.forEach(function (b) { colorBody(b, current); });
            render();
        }
        // Draws only when something changed: a new frame while playing (every frame in turn with
        // measure), the camera moved (the controls' change event), a control used.
        function tick(now) {
            if (playing && last !== null) {
                var k;
                if (measureSeconds > 0) k = (current + 1) % frameCount;
                else {
                    playTime += (now - last) / 1000 * speed;
                    if (playTime > times[frameCount - 1]) playTime = times[0];  // loop
                    k = frameAt(playTime);
                }
                if (k !== current) {
                    var start = performance.now();
                    showFrame(k);
                    render();
                    updateMs += performance.now() - start;
                }
            }
            last = now;
            if (measureSeconds > 0) {
                // Every rAF draws the next frame; data-fps is the frames drawn per wall second.
                if (measureStart === null) { measureStart = now; drawn = 0; updateMs = 0; }
                else {
                    ++drawn;
                    statusElement.setAttribute('data-fps', (1000 * drawn / (now - measureStart)).toFixed(1));
                    statusElement.setAttribute('data-update-ms', (updateMs / drawn).toFixed(2));
                    if (now - measureStart > 1000 * measureSeconds) { measureSeconds = 0; playing = false; updateClock(); }
                }
            }
            requestAnimationFrame(tick);
        }
        controls.addEventListener('change', cameraMoved);

        updateColorBar();
        showFrame(Math.round(numberParam('frame', 0)));
        playTime = times[current];
        render();
        // Load time: from the navigation's start (performance.now()'s origin) to the first frame on
        // screen, with its parts: HTML and scripts parsed, data decoded, scene built and drawn, and
        // the first frame presented. Presented when the second animation frame after the drawing
        // begins (the compositor has taken it); in software WebGL this first presentation takes
        // 0.1-0.3 s, which counted as the first frames of playing before.
        var builtMs = performance.now();
        requestAnimationFrame(function () {
            requestAnimationFrame(function () {
                var readyMs = performance.now();
                statusElement.setAttribute('data-load-ms', readyMs.toFixed(0));
                statusElement.setAttribute('data-parse-ms', startMs.toFixed(0));
                statusElement.setAttribute('data-decode-ms', (decodedMs - startMs).toFixed(0));
                statusElement.setAttribute('data-build-ms', (builtMs - decodedMs).toFixed(0));
                statusElement.setAttribute('data-present-ms', (readyMs - builtMs).toFixed(0));
                statusElement.setAttribute('data-ready', '1');
                requestAnimationFrame(tick);
            });
        });
    }  // start
})();
