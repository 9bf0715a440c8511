// Reads a .glb or .gltf back, independently of subshade's writer, and prints
// what a loader would see, for tests/test_gltf.c to compare with its input:
//   vertices N
//   primitive MODE COMPONENT_TYPE|- COUNT MATERIAL|-   (one per primitive)
//   c V1 V2 ...   one line per index: the attributes named on the command
//                 line, their components in order
// usage: node dump.mjs FILE SEMANTIC...
import { readFileSync } from 'node:fs';

const [file, ...semantics] = process.argv.slice(2);
const bytes = readFileSync(file);
let json, bin;
if (bytes.readUInt32LE(0) === 0x46546c67) {
    if (bytes.readUInt32LE(4) !== 2 || bytes.readUInt32LE(8) !== bytes.length) throw new Error('bad GLB header');
    let at = 12;
    while (at < bytes.length) {
        const len = bytes.readUInt32LE(at), type = bytes.readUInt32LE(at + 4);
        if (len % 4 || at % 4) throw new Error('GLB chunk not 4-byte aligned');
        const data = bytes.subarray(at + 8, at + 8 + len);
        if (type === 0x4e4f534a) json = JSON.parse(data.toString('utf8'));
        else if (type === 0x004e4942) bin = data;
        at += 8 + len;
    }
} else {
    json = JSON.parse(bytes.toString('utf8'));
    if (json.buffers) {
        const uri = json.buffers[0].uri, head = 'data:application/octet-stream;base64,';
        if (!uri.startsWith(head)) throw new Error('buffer is not a base64 data URI');
        bin = Buffer.from(uri.slice(head.length), 'base64');
    }
}
const sizes = { SCALAR: 1, VEC2: 2, VEC3: 3, VEC4: 4 };
function read(index) {
    const a = json.accessors[index], v = json.bufferViews[a.bufferView];
    const n = sizes[a.type], at = (v.byteOffset || 0) + (a.byteOffset || 0), out = [];
    const get = { 5126: (o) => bin.readFloatLE(o), 5125: (o) => bin.readUInt32LE(o), 5123: (o) => bin.readUInt16LE(o) }[a.componentType];
    const w = { 5126: 4, 5125: 4, 5123: 2 }[a.componentType];
    for (let i = 0; i < a.count; i++) {
        const e = [];
        for (let k = 0; k < n; k++) e.push(get(at + (i * n + k) * w));
        out.push(e);
    }
    return { a, out };
}
const lines = [];
const mesh = json.meshes ? json.meshes[0] : { primitives: [] };
lines.push(`vertices ${mesh.primitives.length ? json.accessors[mesh.primitives[0].attributes.POSITION].count : 0}`);
for (const p of mesh.primitives) {
    const attrs = semantics.map((s) => {
        if (!(s in p.attributes)) throw new Error(`no attribute ${s}`);
        return read(p.attributes[s]).out;
    });
    const name = p.material === undefined ? '-' : json.materials[p.material].name;
    let idx;
    if (p.indices === undefined) {
        idx = attrs.length ? attrs[0].map((_, i) => i) : [];
        lines.push(`primitive ${p.mode ?? 4} - ${idx.length} ${name}`);
    } else {
        const r = read(p.indices);
        idx = r.out.map((e) => e[0]);
        lines.push(`primitive ${p.mode ?? 4} ${r.a.componentType} ${idx.length} ${name}`);
    }
    const num = (x) => (Object.is(x, -0) ? '-0' : String(x));
    for (const i of idx) lines.push('c ' + attrs.map((a) => a[i].map(num).join(' ')).join(' '));
}
process.stdout.write(lines.join('\n') + '\n');
