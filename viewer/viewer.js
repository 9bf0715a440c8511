/* subshade viewer: the page `subshade view` writes.  The mesh data (level-L
 * limit positions, n_L, n_S and the blend functions b of A1-A4 before the
 * power) is embedded; the blend n_B = normalize((1 - b^p) n_L + b^p n_S)
 * runs per fragment on the GPU, so p moves without CPU work.  Camera, lights
 * and the band modes follow `subshade render` (src/render/camera.c,
 * render.c, shade_modes.c) so that the same state gives the same picture. */
'use strict';

const SS_FIELDS = ['nL', 'nS', 'A1', 'A2', 'A3', 'A4'];
const SS_MODES = ['shaded', 'isophotes', 'reflection', 'weights', 'angle', 'ev'];
/* As src/render/camera.c: named views (azimuth, elevation) and the frames of
 * the up axes (columns right, up, front in world coordinates). */
const SS_VIEWS = { front: [0, 0], back: [180, 0], right: [90, 0], left: [-90, 0], top: [0, 90], bottom: [0, -90] };
const SS_UP = {
    y: [[1, 0, 0], [0, 1, 0], [0, 0, 1]], z: [[1, 0, 0], [0, 0, 1], [0, -1, 0]],
    x: [[0, -1, 0], [1, 0, 0], [0, 0, 1]], '-x': [[0, 1, 0], [-1, 0, 0], [0, 0, 1]],
    '-y': [[1, 0, 0], [0, -1, 0], [0, 0, -1]], '-z': [[1, 0, 0], [0, 0, -1], [0, 1, 0]],
};

/* ---- loading: base64 -> (gunzip) -> module blob URLs ---- */

function ssBytes(id) {
    const s = atob(document.getElementById(id).textContent.trim());
    const b = new Uint8Array(s.length);
    for (let i = 0; i < s.length; i++) b[i] = s.charCodeAt(i);
    return b;
}

async function ssGunzip(bytes) {
    const stream = new Blob([bytes]).stream().pipeThrough(new DecompressionStream('gzip'));
    return new Response(stream).text();
}

function ssModuleUrl(text) {
    return URL.createObjectURL(new Blob([text], { type: 'text/javascript' }));
}

function ssReport(msg) {
    const el = document.getElementById('ss-status');
    el.textContent += (el.textContent && el.textContent !== 'loading' ? '\n' : '') + msg;
    document.documentElement.dataset.errors = (+(document.documentElement.dataset.errors || 0) + 1).toString();
}

/* The message and where (Firefox's stack omits the message). */
function ssErrorText(e) {
    return e && e.stack ? String(e) + '\n' + e.stack : String(e);
}

function subshadeBoot() {
    window.addEventListener('error', e => ssReport('error: ' + e.message));
    window.addEventListener('unhandledrejection', e => ssReport('error: ' + ssErrorText(e.reason)));
    (async () => {
        const core = ssModuleUrl(await ssGunzip(ssBytes('ss-lib-three-core')));
        const threeText = (await ssGunzip(ssBytes('ss-lib-three'))).split('@SS_THREE_CORE_URL@').join(core);
        const THREE = await import(ssModuleUrl(threeText));
        const GUI = (await import(ssModuleUrl(await ssGunzip(ssBytes('ss-lib-gui'))))).default;
        const meta = JSON.parse(document.getElementById('ss-meta').textContent);
        const t0 = performance.now(), el = document.getElementById('ss-data');
        let data = ssBytes('ss-data');
        if (el.dataset.encoding === 'gzip') {
            const stream = new Blob([data]).stream().pipeThrough(new DecompressionStream('gzip'));
            data = new Uint8Array(await new Response(stream).arrayBuffer());
        }
        data = data.buffer;
        document.documentElement.dataset.decodeMs = Math.round(performance.now() - t0);
        ssStart(THREE, GUI, meta, data);
    })().catch(e => ssReport('error: ' + ssErrorText(e)));
}

/* ---- state <-> URL fragment ---- */

function ssParseState(defaults, hash) {
    const s = JSON.parse(JSON.stringify(defaults));
    s.left = 'nL'; s.split = 0; s.ui = 1; s.bar = 1; s.shin = defaults.shin || 48; s.up = defaults.up || 'y'; s.target = defaults.target || null; s.blend = 'fragment'; s.range = 0;
    const nums = (v, n) => { const a = v.split(',').map(Number); return a.length === n && a.every(isFinite) ? a : null; };
    for (const kv of hash.replace(/^#/, '').split('&')) {
        if (!kv) continue;
        const [k, raw] = kv.split('=');
        const v = decodeURIComponent(raw || '');
        if ((k === 'field' || k === 'left' || k === 'against') && SS_FIELDS.includes(v)) s[k] = v;
        else if (k === 'mode' && SS_MODES.includes(v)) s.mode = v;
        else if (k === 'wire' && ['none', 'control', 'level'].includes(v)) s.wire = v;
        else if (k === 'blend' && ['fragment', 'vertex'].includes(v)) s.blend = v;
        else if (k === 'view' && SS_VIEWS[v]) s.view = SS_VIEWS[v].slice();
        else if (k === 'up' && SS_UP[v.replace(/^\+/, '')]) s.up = v.replace(/^\+/, '');
        else if (k === 'target' && (v === 'none' || nums(v, 4) || nums(v, 3))) s.target = v === 'none' ? null : (nums(v, 4) || nums(v, 3).concat([0]));
        else if (k === 'view' && nums(v, 2)) { s.view = nums(v, 2); s.view[1] = Math.max(-90, Math.min(90, s.view[1])); }
        else if ((k === 'light' || k === 'dir') && nums(v, 3)) s[k] = nums(v, 3);
        else if (['p', 'zoom', 'fov', 'stripes', 'shin', 'range'].includes(k) && isFinite(+v) && +v >= 0) s[k] = +v;
        else if (k === 'sharp') s.sharp = { 0: 'none', 1: 'both', none: 'none', level: 'level', control: 'control', both: 'both' }[v] || s.sharp;
        else if (['split', 'ui', 'ortho', 'bar'].includes(k)) s[k] = v === '1' ? 1 : 0;
    }
    if (!(s.p > 0)) s.p = 1;
    if (!(s.zoom > 0)) s.zoom = 1;
    if (!(s.fov > 0.1 && s.fov < 170)) s.fov = 30;
    s.stripes = Math.max(1, Math.min(1000, Math.round(s.stripes) || 16));
    return s;
}

function ssFormatState(s) {
    const r = x => +x.toPrecision(6);
    return '#field=' + s.field + '&p=' + r(s.p) + '&mode=' + s.mode + '&view=' + r(s.view[0]) + ',' + r(s.view[1]) +
        '&zoom=' + r(s.zoom) + '&stripes=' + s.stripes + '&light=' + s.light.map(r).join(',') +
        '&dir=' + s.dir.map(r).join(',') + '&shin=' + r(s.shin) + '&against=' + s.against + '&wire=' + s.wire +
        '&sharp=' + s.sharp + '&split=' + s.split + '&left=' + s.left + '&blend=' + s.blend + (s.ortho ? '&ortho=1' : '') +
        (s.fov !== 30 ? '&fov=' + r(s.fov) : '') + (s.range ? '&range=' + r(s.range) : '') + (s.bar ? '' : '&bar=0') + (s.ui ? '' : '&ui=0') +
        (s.up !== 'y' ? '&up=' + s.up : '') + (s.target ? '&target=' + s.target.map(r).join(',') : '');
}

/* ---- shaders ---- */

const SS_VERT = `
precision highp float;
uniform mat4 modelViewMatrix, projectionMatrix, viewMatrix;
uniform float uP;
uniform vec2 uSel1, uSel2;      /* per field: x = weight slot 0..3 or -1 (nL) / -2 (nS) */
in vec3 position;
in vec2 nl, ns;
in vec4 bw;
out vec3 vPos, vNL, vNS, vN1, vN2;
out vec2 vB, vW;
vec3 octDecode(vec2 e) {
    vec3 n = vec3(e, 1.0 - abs(e.x) - abs(e.y));
    float t = max(-n.z, 0.0);
    n.x += n.x >= 0.0 ? -t : t;
    n.y += n.y >= 0.0 ? -t : t;
    return normalize(n);
}
float pick(float sel) { return sel < -1.5 ? 1.0 : sel < -0.5 ? 0.0 : bw[int(sel)]; }
float powp(float b) { return b > 0.0 ? pow(b, uP) : 0.0; }
void main() {
    vec4 c = modelViewMatrix * vec4(position, 1.0);
    vPos = c.xyz;
    mat3 rot = mat3(viewMatrix);
    vNL = rot * octDecode(nl);
    vNS = rot * octDecode(ns);
    vB = vec2(pick(uSel1.x), pick(uSel2.x));
    vW = vec2(powp(vB.x), powp(vB.y));
    /* per-vertex blend, for comparison with the per-fragment one */
    vN1 = (1.0 - vW.x) * vNL + vW.x * vNS;
    vN2 = (1.0 - vW.y) * vNL + vW.y * vNS;
    gl_Position = projectionMatrix * c;
}`;

const SS_FRAG = `
precision highp float;
uniform float uP, uStripes, uShin, uRange, uOrtho;
uniform int uMode, uPerVertex;
uniform vec3 uKey, uFill, uIso, uE1, uE2, uMat;
in vec3 vPos, vNL, vNS, vN1, vN2;
in vec2 vB, vW;
out vec4 outColor;
const float PI = 3.14159265358979323846;
float powp(float b) { return b > 0.0 ? pow(b, uP) : 0.0; }
/* n_B = normalize((1 - b^p) n_L + b^p n_S), b interpolated: per fragment */
vec3 blendN(float b, vec3 perVertex) {
    if (uPerVertex == 1) return normalize(perVertex);
    float w = powp(b);
    return normalize((1.0 - w) * normalize(vNL) + w * normalize(vNS));
}
float sqInt(float x) { float h = floor(x / 2.0); float r = x - 2.0 * h - 1.0; return h + max(r, 0.0); }
float bandDark(float s, float w) {
    if (w < 1e-6) return mod(floor(s), 2.0) != 0.0 ? 1.0 : 0.0;
    if (w > 4.0) return 0.5;
    return (sqInt(s + w / 2.0) - sqInt(s - w / 2.0)) / w;
}
float wrapD(float d) { d = mod(d + uStripes / 2.0, uStripes) - uStripes / 2.0; return d; }
vec3 srgbToLinear(vec3 c) { return mix(c / 12.92, pow((c + 0.055) / 1.055, vec3(2.4)), step(0.04045, c)); }
vec3 linearToSrgb(vec3 c) {
    c = clamp(c, 0.0, 1.0);
    return mix(12.92 * c, 1.055 * pow(c, vec3(1.0 / 2.4)) - 0.055, step(0.0031308, c));
}
vec3 viridis(float t) {
    const vec3 k[9] = vec3[9](vec3(68, 1, 84), vec3(71, 44, 122), vec3(59, 81, 139), vec3(44, 113, 142),
        vec3(33, 144, 141), vec3(39, 173, 129), vec3(92, 200, 99), vec3(170, 220, 50), vec3(253, 231, 37));
    float x = clamp(t, 0.0, 1.0) * 8.0;
    int i = min(int(x), 7);
    return mix(k[i], k[i + 1], x - float(i)) / 255.0;
}
void main() {
    vec3 n = blendN(vB.x, vN1);
    vec3 n2 = blendN(vB.y, vN2);
    vec3 vv = uOrtho > 0.5 ? vec3(0.0, 0.0, -1.0) : normalize(vPos);
    if (!gl_FrontFacing) n = -n;     /* two-sided lighting, as the renderer */
    vec3 col;
    if (uMode == 1 || uMode == 2) {
        float s;
        if (uMode == 1) s = uStripes * 0.5 * (dot(n, uIso) + 1.0);
        else {
            vec3 r = reflect(vv, n);
            s = uStripes * atan(dot(r, uE2), dot(r, uE1)) / (2.0 * PI);
        }
        float dx = dFdx(s), dy = dFdy(s);
        if (uMode == 2) { dx = wrapD(dx); dy = wrapD(dy); }
        float dark = bandDark(s, length(vec2(dx, dy)));
        col = vec3(0.92 * (1.0 - dark) + 0.015 * dark);
    } else if (uMode == 3 || uMode == 4) {
        float s;
        if (uMode == 3) s = uPerVertex == 1 ? vW.x : powp(vB.x);
        else {
            vec3 a = gl_FrontFacing ? n : -n;
            s = degrees(atan(length(cross(a, n2)), dot(a, n2)));
        }
        float dh = -dot(n, vv);
        col = srgbToLinear(viridis(s / uRange)) * (0.55 + 0.45 * max(dh, 0.0));
    } else {
        float dk = dot(n, uKey), df = dot(n, uFill);
        float diff = 0.08 + 0.80 * max(dk, 0.0) + 0.28 * max(df, 0.0);
        float spec = 0.0;
        if (dk > 0.0) {
            float nh = dot(n, normalize(uKey - vv));
            if (nh > 0.0) spec = 0.30 * pow(nh, uShin);
        }
        col = uMat * diff + spec;
    }
    outColor = vec4(linearToSrgb(col), 1.0);
}`;

/* ---- the viewer ---- */

function ssStart(THREE, GUI, meta, buffer) {
    const arr = name => {
        const [off, count, type] = meta.arrays[name];
        const T = { f32: Float32Array, u32: Uint32Array, i16: Int16Array, u16: Uint16Array }[type];
        return new T(buffer, off, count);
    };
    const unit = v => { const l = Math.hypot(v[0], v[1], v[2]); return l > 1e-12 ? v.map(x => x / l) : null; };
    /* a field the page lacks (A3 below its level) shows as n_L, and says so */
    const parse = h => {
        const s = ssParseState(meta.state, h);
        for (const k of ['field', 'left', 'against'])
            if (meta.missing.includes(s[k])) { console.warn(s[k] + ' is not in this page'); s[k] = 'nL'; }
        return s;
    };
    let state = parse(location.hash);
    const canvas = document.getElementById('ss-canvas');
    const renderer = new THREE.WebGLRenderer({ canvas, antialias: true });
    renderer.setPixelRatio(window.devicePixelRatio || 1);
    renderer.setClearColor(0xffffff, 1);
    renderer.autoClear = false;
    const scene = new THREE.Scene();

    /* Level-L surface: polygons split into fans around their first corner. */
    const fs = arr('faceStart'), fv = arr('faceVerts');
    const nf = fs.length - 1;
    const tri = new Uint32Array(3 * (fv.length - 2 * nf));
    const edges = new Uint32Array(2 * fv.length);
    for (let f = 0, t = 0; f < nf; f++) {
        const s = fs[f], e = fs[f + 1];
        for (let j = s + 1; j + 1 < e; j++) { tri[t++] = fv[s]; tri[t++] = fv[j]; tri[t++] = fv[j + 1]; }
        for (let j = s; j < e; j++) { edges[2 * j] = fv[j]; edges[2 * j + 1] = fv[j + 1 < e ? j + 1 : s]; }
    }
    const geo = new THREE.BufferGeometry();
    geo.setAttribute('position', new THREE.BufferAttribute(arr('position'), 3));
    geo.setAttribute('nl', new THREE.BufferAttribute(arr('nL'), 2, true));
    geo.setAttribute('ns', new THREE.BufferAttribute(arr('nS'), 2, true));
    geo.setAttribute('bw', new THREE.BufferAttribute(arr('b'), 4, true));
    geo.setIndex(new THREE.BufferAttribute(tri, 1));
    const uniforms = {
        uP: { value: 1 }, uSel1: { value: new THREE.Vector2() }, uSel2: { value: new THREE.Vector2() },
        uStripes: { value: 16 }, uShin: { value: 48 }, uRange: { value: 1 }, uOrtho: { value: 0 },
        uMode: { value: 0 }, uPerVertex: { value: 0 },
        uKey: { value: new THREE.Vector3(...unit([-0.45, 0.55, 0.70])) },
        uFill: { value: new THREE.Vector3(...unit([0.70, -0.15, 0.45])) },
        uIso: { value: new THREE.Vector3() }, uE1: { value: new THREE.Vector3() }, uE2: { value: new THREE.Vector3() },
        uMat: { value: new THREE.Vector3() },
    };
    const material = new THREE.RawShaderMaterial({
        glslVersion: THREE.GLSL3, vertexShader: SS_VERT, fragmentShader: SS_FRAG, uniforms,
        side: THREE.DoubleSide, polygonOffset: true, polygonOffsetFactor: 1, polygonOffsetUnits: 1,
    });
    const mesh = new THREE.Mesh(geo, material);
    mesh.frustumCulled = false;
    scene.add(mesh);

    const wireMat = new THREE.LineBasicMaterial({ color: new THREE.Color().setRGB(0.08, 0.08, 0.1, THREE.SRGBColorSpace) });
    const levelGeo = new THREE.BufferGeometry();
    levelGeo.setAttribute('position', geo.getAttribute('position'));
    levelGeo.setIndex(new THREE.BufferAttribute(edges, 1));
    const levelWire = new THREE.LineSegments(levelGeo, wireMat);
    const controlGeo = new THREE.BufferGeometry();
    controlGeo.setAttribute('position', new THREE.BufferAttribute(arr('controlPosition'), 3));
    controlGeo.setIndex(new THREE.BufferAttribute(arr('controlEdges'), 1));
    const controlWire = new THREE.LineSegments(controlGeo, wireMat);
    for (const w of [levelWire, controlWire]) { w.frustumCulled = false; w.visible = false; scene.add(w); }

    /* Sharp edges, of the control net and of level L on the surface: orange
     * when infinitely sharp, lighter as the sharpness left falls towards 0
     * (semi-sharp).  The surface's polygon offset keeps its lines in front. */
    const hot = new THREE.Color().setRGB(1.0, 0.42, 0.0, THREE.SRGBColorSpace);
    const mild = new THREE.Color().setRGB(1.0, 0.80, 0.55, THREE.SRGBColorSpace);
    function sharpLinesOf(edges, values, points) {
        const g = new THREE.BufferGeometry();
        const p = new Float32Array(6 * values.length), col = new Float32Array(6 * values.length);
        for (let i = 0; i < values.length; i++) {
            const c = mild.clone().lerp(hot, Math.min(values[i], 10) / 10);
            for (let j = 0; j < 2; j++) {
                const v = edges[2 * i + j];
                p.set(points.subarray(3 * v, 3 * v + 3), 6 * i + 3 * j);
                col.set([c.r, c.g, c.b], 6 * i + 3 * j);
            }
        }
        g.setAttribute('position', new THREE.BufferAttribute(p, 3));
        g.setAttribute('color', new THREE.BufferAttribute(col, 3));
        const l = new THREE.LineSegments(g, new THREE.LineBasicMaterial({ vertexColors: true }));
        l.frustumCulled = false;
        l.visible = false;
        l.renderOrder = 1; /* over the wireframe where both run */
        scene.add(l);
        return l;
    }
    const sharpS = arr('sharpness'), levelS = arr('levelSharpness');
    const sharpLines = sharpLinesOf(arr('sharpEdges'), sharpS, arr('controlPosition'));
    const levelSharpLines = sharpLinesOf(arr('levelSharpEdges'), levelS, arr('position'));

    /* EV markers: a dot and the valence, drawn with the depth test. */
    const evGroup = new THREE.Group();
    const evV = arr('evVertex'), evVal = arr('evValence'), pos = arr('position'), nlq = arr('nL');
    const labelTex = {};
    for (let i = 0; i < evV.length && i < 4096; i++) {
        const val = evVal[i];
        if (!labelTex[val]) {
            const c = document.createElement('canvas');
            c.width = 128; c.height = 64;
            const g = c.getContext('2d');
            g.fillStyle = '#d62020'; g.beginPath(); g.arc(32, 32, 9, 0, 2 * Math.PI); g.fill();
            g.fillStyle = '#141414'; g.font = 'bold 30px sans-serif'; g.textBaseline = 'middle';
            g.fillText(String(val), 46, 33);
            labelTex[val] = new THREE.CanvasTexture(c);
            labelTex[val].colorSpace = THREE.SRGBColorSpace;
        }
        /* no depth test (the label would sink into the surface beside the
         * point); markers on the far side are hidden by their normal instead */
        const sp = new THREE.Sprite(new THREE.SpriteMaterial({ map: labelTex[val], sizeAttenuation: false, depthTest: false }));
        const v = evV[i];
        /* lifted off the surface along n_L so the depth test keeps it visible */
        let ex = nlq[2 * v] / 32767, ey = nlq[2 * v + 1] / 32767, ez = 1 - Math.abs(ex) - Math.abs(ey);
        if (ez < 0) { const ox = ex; ex = (1 - Math.abs(ey)) * Math.sign(ox || 1); ey = (1 - Math.abs(ox)) * Math.sign(ey || 1); }
        const n = unit([ex, ey, ez]) || [0, 0, 0], lift = 0.01 * meta.radius;
        sp.position.set(pos[3 * v] + lift * n[0], pos[3 * v + 1] + lift * n[1], pos[3 * v + 2] + lift * n[2]);
        sp.userData.normal = n;
        sp.center.set(0.25, 0.5);
        sp.scale.set(0.11, 0.055, 1);
        evGroup.add(sp);
    }
    evGroup.visible = false;
    scene.add(evGroup);

    /* The renderer's camera (src/render/camera.c): the bounding sphere (center,
     * radius) seen from azimuth / elevation fills 92% of the smaller side of
     * the viewport at zoom 1. */
    const persp = new THREE.PerspectiveCamera(30, 1, 1, 2);
    const ortho = new THREE.OrthographicCamera(-1, 1, 1, -1, 1, 2);
    function placeCamera(w, h) {
        const a = state.view[0] * Math.PI / 180, e = state.view[1] * Math.PI / 180, Rs = meta.radius || 1;
        /* the view in the up axis's frame m, rotated to world coordinates */
        const m = SS_UP[state.up] || SS_UP.y, world = v => [0, 1, 2].map(i => m[0][i] * v[0] + m[1][i] * v[1] + m[2][i] * v[2]);
        const b0 = [Math.cos(e) * Math.sin(a), Math.sin(e), Math.cos(e) * Math.cos(a)];
        const r0 = [Math.cos(a), 0, -Math.sin(a)];
        const back = world(b0), up = world([b0[1] * r0[2] - b0[2] * r0[1], b0[2] * r0[0] - b0[0] * r0[2],
            b0[0] * r0[1] - b0[1] * r0[0]]);
        /* a target frames its sphere; off is its distance from the scene's centre */
        const t4 = state.target, center = t4 ? t4.slice(0, 3) : meta.center, R = t4 && t4[3] > 0 ? t4[3] : Rs;
        const off = t4 ? Math.hypot(...center.map((c, i) => c - meta.center[i])) : 0;
        const half = 0.5 * state.fov * Math.PI / 180, small = Math.min(w, h);
        const cam = state.ortho ? ortho : persp;
        const dist = state.ortho ? off + 3 * Rs : R / Math.sin(half);
        if (state.ortho) {
            const hs = R / (0.92 * state.zoom);
            ortho.left = -hs * w / small; ortho.right = hs * w / small;
            ortho.top = hs * h / small; ortho.bottom = -hs * h / small;
            ortho.near = Rs; ortho.far = dist + off + 2 * Rs;
        } else {
            const t = Math.tan(half) / (0.92 * state.zoom);
            persp.fov = 2 * Math.atan(t * h / small) * 180 / Math.PI;
            persp.aspect = w / h;
            persp.near = 1e-3 * R; persp.far = dist + off + 2 * Rs;
        }
        cam.position.set(...center.map((c, i) => c + dist * back[i]));
        cam.up.set(...up);
        cam.lookAt(...center);
        cam.updateProjectionMatrix();
        cam.updateMatrixWorld();
        return cam;
    }

    /* Reflection frame as the renderer: e1 is the axis (z, or x when d is
     * nearly z) made perpendicular to d, e2 = d x e1. */
    function stripeFrame(d) {
        let a = Math.abs(d[2]) > 0.9 ? [1, 0, 0] : [0, 0, 1];
        const ad = a[0] * d[0] + a[1] * d[1] + a[2] * d[2];
        const e1 = unit(a.map((x, i) => x - ad * d[i])) || [0, 0, 1];
        const e2 = [d[1] * e1[2] - d[2] * e1[1], d[2] * e1[0] - d[0] * e1[2], d[0] * e1[1] - d[1] * e1[0]];
        return [e1, e2];
    }

    const slot = f => f === 'nL' ? -1 : f === 'nS' ? -2 : SS_FIELDS.indexOf(f) - 2;
    /* Largest vertex angle between two fields at this p, rounded up to a
     * 1-2-5 step (the colour range of angle mode, as the renderer's). */
    const rangeCache = {};
    function angleRange(f1, f2) {
        const key = f1 + ' ' + f2 + ' ' + state.p;
        if (!(key in rangeCache)) rangeCache[key] = angleRangeOf(f1, f2);
        return rangeCache[key];
    }
    function angleRangeOf(f1, f2) {
        const B = arr('b'), NL = arr('nL'), NS = arr('nS'), nv = NL.length / 2; /* vertices or sectors */
        const dec = (q, v) => {
            let x = q[2 * v] / 32767, y = q[2 * v + 1] / 32767, z = 1 - Math.abs(x) - Math.abs(y);
            const t = Math.max(-z, 0); x += x >= 0 ? -t : t; y += y >= 0 ? -t : t;
            const l = Math.hypot(x, y, z); return [x / l, y / l, z / l];
        };
        const field = (f, v) => {
            const s = slot(f), nl = dec(NL, v), ns = dec(NS, v);
            const b = s === -1 ? 0 : s === -2 ? 1 : B[4 * v + s] / 65535, w = b > 0 ? Math.pow(b, state.p) : 0;
            return unit(nl.map((x, i) => (1 - w) * x + w * ns[i])) || nl;
        };
        let m = 0;
        for (let v = 0; v < nv; v++) {
            const a = field(f1, v), b = field(f2, v);
            const c = [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]];
            m = Math.max(m, Math.atan2(Math.hypot(...c), a[0] * b[0] + a[1] * b[1] + a[2] * b[2]) * 180 / Math.PI);
        }
        if (m < 1e-9) return 1;
        const p = Math.pow(10, Math.floor(Math.log10(m)));
        for (const s of [1, 2, 5, 10]) if (s * p >= m * (1 - 1e-9)) return s * p;
        return 10 * p;
    }

    const bar = document.getElementById('ss-bar');
    function drawBar(lo, hi, title, x) {
        const W = 70, H = Math.max(80, Math.round(bar.parentElement.clientHeight * 0.5));
        bar.width = W; bar.height = H; bar.style.left = x + 'px';
        const g = bar.getContext('2d');
        g.clearRect(0, 0, W, H);
        const top = 20, bh = H - 30;
        for (let y = 0; y < bh; y++) {
            const t = 1 - y / (bh - 1), x8 = Math.min(t * 8, 8), i = Math.min(Math.floor(x8), 7), f = x8 - i;
            const K = [[68, 1, 84], [71, 44, 122], [59, 81, 139], [44, 113, 142], [33, 144, 141], [39, 173, 129],
                [92, 200, 99], [170, 220, 50], [253, 231, 37]];
            g.fillStyle = 'rgb(' + [0, 1, 2].map(c => Math.round((1 - f) * K[i][c] + f * K[i + 1][c])).join(',') + ')';
            g.fillRect(4, top + y, 16, 1);
        }
        g.strokeStyle = '#141414'; g.strokeRect(3.5, top - 0.5, 17, bh + 1);
        g.fillStyle = '#141414'; g.font = '11px sans-serif'; g.textBaseline = 'middle';
        for (let i = 0; i <= 4; i++) g.fillText(String(+(lo + (hi - lo) * i / 4).toPrecision(3)), 24, top + bh - bh * i / 4);
        g.textBaseline = 'top'; g.fillText(title, 2, 2);
    }

    const labels = document.getElementById('ss-labels');
    function render() {
        const W = canvas.clientWidth, H = canvas.clientHeight;
        if (W === 0 || H === 0) return;
        renderer.setSize(W, H, false);
        const mode = SS_MODES.indexOf(state.mode);
        const iso = unit(state.light) || [0.3, 0.45, 1].map(x => x / Math.hypot(0.3, 0.45, 1));
        const d = unit(state.dir) || [0, 1, 0], [e1, e2] = stripeFrame(d);
        const u = uniforms;
        u.uP.value = state.p; u.uStripes.value = state.stripes; u.uShin.value = state.shin;
        u.uMode.value = mode === 5 ? 0 : mode; u.uPerVertex.value = state.blend === 'vertex' ? 1 : 0;
        u.uOrtho.value = state.ortho ? 1 : 0;
        u.uIso.value.set(...iso); u.uE1.value.set(...e1); u.uE2.value.set(...e2);
        u.uMat.value.set(...state.color.map(c => c <= 0.04045 ? c / 12.92 : Math.pow((c + 0.055) / 1.055, 2.4)));
        /* as the renderer: a blue wire in the band modes, visible on black bands */
        const band = state.mode === 'isophotes' || state.mode === 'reflection';
        wireMat.color.setRGB(band ? 0.15 : 0.08, band ? 0.45 : 0.08, band ? 0.95 : 0.1, THREE.SRGBColorSpace);
        levelWire.visible = state.wire === 'level';
        controlWire.visible = state.wire === 'control';
        sharpLines.visible = (state.sharp === 'control' || state.sharp === 'both') && sharpS.length > 0;
        levelSharpLines.visible = (state.sharp === 'level' || state.sharp === 'both') && levelS.length > 0;
        evGroup.visible = state.mode === 'ev';
        const views = state.split ? [state.left, state.field] : [state.field];
        const cbar = (state.mode === 'weights' || state.mode === 'angle') && state.bar;
        /* As the renderer, a colour bar takes the right 16% of the picture. */
        const vw = cbar ? Math.round(W * 0.84) : W;
        renderer.setScissorTest(true);
        renderer.setViewport(0, 0, W, H); renderer.setScissor(0, 0, W, H); renderer.clear();
        labels.innerHTML = '';
        let range = 1;
        views.forEach((f, k) => {
            const x0 = Math.round(k * vw / views.length), x1 = Math.round((k + 1) * vw / views.length);
            const cam = placeCamera(x1 - x0, H);
            if (evGroup.visible)
                for (const sp of evGroup.children) {
                    const n = sp.userData.normal, q = sp.position, e = cam.position;
                    const toEye = state.ortho ? cam.getWorldDirection(new THREE.Vector3()).negate()
                        : new THREE.Vector3(e.x - q.x, e.y - q.y, e.z - q.z);
                    sp.visible = n[0] * toEye.x + n[1] * toEye.y + n[2] * toEye.z > 0;
                }
            u.uSel1.value.set(slot(f), 0);
            u.uSel2.value.set(slot(state.against), 0);
            if (state.mode === 'angle') range = state.range > 0 ? state.range : angleRange(f, state.against);
            u.uRange.value = state.mode === 'angle' ? range : 1;
            renderer.setViewport(x0, 0, x1 - x0, H); renderer.setScissor(x0, 0, x1 - x0, H);
            renderer.render(scene, cam);
            if (views.length > 1) {
                const el = document.createElement('div');
                el.className = 'ss-label'; el.style.left = (x0 + 6) + 'px';
                el.textContent = f + (f[0] === 'A' ? ', p = ' + +state.p.toPrecision(3) : '');
                labels.appendChild(el);
            }
        });
        bar.hidden = !cbar;
        if (cbar) drawBar(0, range, state.mode === 'weights' ? 'b^p' : 'angle (°)', vw + 0.3 * (W - vw) - 20);
    }

    let pending = false, hashTimer = 0;
    function changed() {
        if (!pending) { pending = true; requestAnimationFrame(() => { pending = false; render(); }); }
        clearTimeout(hashTimer);
        hashTimer = setTimeout(() => history.replaceState(null, '', ssFormatState(state)), 150);
        if (gui) gui.controllersRecursive().forEach(c => c.updateDisplay());
    }

    /* Orbit: drag turns azimuth / elevation, the wheel zooms (the state is
     * always the renderer's --view and --zoom). */
    let drag = null;
    canvas.addEventListener('pointerdown', e => { drag = [e.clientX, e.clientY]; canvas.setPointerCapture(e.pointerId); });
    canvas.addEventListener('pointerup', () => { drag = null; });
    canvas.addEventListener('pointermove', e => {
        if (!drag) return;
        state.view[0] -= 0.4 * (e.clientX - drag[0]);
        state.view[1] = Math.max(-90, Math.min(90, state.view[1] + 0.4 * (e.clientY - drag[1])));
        drag = [e.clientX, e.clientY];
        changed();
    });
    canvas.addEventListener('wheel', e => { e.preventDefault(); state.zoom *= Math.exp(-0.001 * e.deltaY); changed(); }, { passive: false });
    window.addEventListener('resize', changed);
    window.addEventListener('hashchange', () => {
        if (location.hash !== ssFormatState(state)) { state = parse(location.hash); bindGui(); changed(); }
    });

    let gui = null;
    /* p on a logarithmic slider: the control holds log10 p. */
    const proxy = {};
    function bindGui() {
        if (gui) gui.destroy();
        gui = null;
        document.body.classList.toggle('ss-ui', !!state.ui);
        if (!state.ui) return;
        gui = new GUI({ title: 'subshade: ' + meta.source });
        gui.domElement.style.width = '260px';
        gui.domElement.style.right = '0'; gui.domElement.style.top = '0';
        Object.defineProperty(proxy, 'log10p', { get: () => Math.log10(state.p), set: v => { state.p = Math.pow(10, v); }, configurable: true });
        Object.defineProperty(proxy, 'pValue', { get: () => +state.p.toPrecision(4), set: v => { if (v > 0) state.p = v; }, configurable: true });
        const fields = SS_FIELDS.filter(f => !meta.missing.includes(f));
        gui.add(state, 'field', fields).onChange(changed);
        gui.add(proxy, 'log10p', -1, Math.log10(5), 0.001).name('log10 p').onChange(changed);
        gui.add(proxy, 'pValue').name('p').onFinishChange(changed);
        gui.add(state, 'mode', SS_MODES).onChange(changed);
        gui.add(state, 'blend', ['fragment', 'vertex']).name('blend at').onChange(changed);
        const look = gui.addFolder('mode settings').close();
        look.add(state, 'shin', 1, 256, 1).name('shininess').onChange(changed);
        look.add(state, 'stripes', 1, 100, 1).onChange(changed);
        look.add(state.dir, '0', -1, 1, 0.01).name('stripe dir x').onChange(changed);
        look.add(state.dir, '1', -1, 1, 0.01).name('stripe dir y').onChange(changed);
        look.add(state.dir, '2', -1, 1, 0.01).name('stripe dir z').onChange(changed);
        look.add(state.light, '0', -1, 1, 0.01).name('light x').onChange(changed);
        look.add(state.light, '1', -1, 1, 0.01).name('light y').onChange(changed);
        look.add(state.light, '2', -1, 1, 0.01).name('light z').onChange(changed);
        look.add(state, 'against', fields).name('angle against').onChange(changed);
        look.add(state, 'range', 0, 90, 0.1).name('angle range (0 auto)').onChange(changed);
        const views = gui.addFolder('views');
        views.add(state, 'wire', ['none', 'control', 'level']).name('wireframe').onChange(changed);
        if (meta.arrays.sharpness[1] > 0)
            views.add(state, 'sharp', { off: 'none', 'on the surface': 'level', 'on the control net': 'control', both: 'both' })
                .name('sharp edges').onChange(changed);
        views.add(state, 'split', { off: 0, on: 1 }).name('side by side').onChange(changed);
        views.add(state, 'left', fields).name('left field').onChange(changed);
        views.add(state, 'bar', { off: 0, on: 1 }).name('colour bar').onChange(changed);
        views.add(state, 'ortho', { perspective: 0, orthographic: 1 }).name('camera').onChange(changed);
        views.add(state, 'up', Object.keys(SS_UP)).name('up axis').onChange(changed);
        views.add({ reset: () => { state.view = meta.state.view.slice(); state.zoom = meta.state.zoom; changed(); } }, 'reset').name('reset view');
        views.add({ png: savePng }, 'png').name('save PNG');
    }
    function savePng() {
        render();
        const a = document.createElement('a');
        a.href = canvas.toDataURL('image/png');
        a.download = (meta.source.replace(/\.[^.]*$/, '') || 'subshade') + '-' + state.field + '.png';
        a.click();
    }
    bindGui();
    render();
    /* the first frame finished, for the time from navigation to a picture */
    renderer.getContext().finish();
    document.documentElement.dataset.readyMs = Math.round(performance.now());
    document.getElementById('ss-status').textContent = '';
    document.documentElement.dataset.state = 'ready';
}
