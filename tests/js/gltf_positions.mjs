// Loads a .glb or .gltf with three.js's GLTFLoader and prints, at requested
// key indices or times, the world position of every node and (for a skinned
// file) the skinned position of every Nth vertex, for tests/interop_gltf.cpp.
//
//   node gltf_positions.mjs FILE [--vertex-stride N] SAMPLE [SAMPLE ...]
//
// SAMPLE is a key index k (the pose at the time of key k of the first
// track, which is the shared time accessor) or @seconds. A .gltf's external
// buffer is read from beside the file (the loading manager maps its URL to a
// data: URL, which node's fetch reads).
//
// The pose of a sample is set by an AnimationMixer playing the file's one
// animation (LoopOnce, clamped, so the last key is not wrapped to 0) with
// mixer.setTime(t), then scene.updateMatrixWorld(true); skinned vertices
// come from SkinnedMesh.getVertexPosition after skeleton.update().
//
// Output (stdout, one JSON object):
//   {"three": version, "animations": n, "clip": {name, duration, tracks: [names]},
//    "keyTimes": [all key times of the first track],
//    "sampleTimes": [t per sample],
//    "nodes": [{"index": glTF node index, "name", "type", "parent": glTF index or -1,
//               "positions": [[x,y,z] per sample]}],
//    "skinned": null | {"name", "bones": n, "vertexCount", "stride",
//               "vertices": [[[x,y,z] per listed vertex] per sample]}}
// Any console.error / console.warn, an exception or a load error makes the
// script print the messages to stderr and exit 1. Usage errors exit 2.

import { readFileSync } from 'node:fs';
import path from 'node:path';

const captured = [];
const original = { error: console.error, warn: console.warn };
for (const level of ['error', 'warn']) {
	console[level] = (...args) => {
		captured.push(`console.${level}: ` + args.map((a) => (a instanceof Error ? a.stack : String(a))).join(' '));
	};
}
function fail(messages, code = 1) {
	for (const m of messages) original.error(m);
	process.exit(code);
}

const args = process.argv.slice(2);
const file = args.shift();
let stride = 0;
const samples = [];
while (args.length) {
	const a = args.shift();
	if (a === '--vertex-stride') {
		stride = Number(args.shift());
		if (!Number.isInteger(stride) || stride < 1) fail(['--vertex-stride needs a positive integer'], 2);
	} else if (/^\d+$/.test(a)) {
		samples.push({ key: Number(a) });
	} else if (/^@[0-9.eE+-]+$/.test(a)) {
		samples.push({ time: Number(a.slice(1)) });
	} else {
		fail([`bad sample "${a}" (a key index or @seconds)`], 2);
	}
}
if (!file || samples.length === 0) fail(['usage: node gltf_positions.mjs FILE [--vertex-stride N] SAMPLE [SAMPLE ...]'], 2);

let THREE, GLTFLoader;
try {
	THREE = await import('three');
	({ GLTFLoader } = await import('three/examples/jsm/loaders/GLTFLoader.js'));
} catch (e) {
	fail([`cannot load three.js (run scripts/setup.sh, which runs npm ci in tests/js): ${e.stack || e}`]);
}

// FileLoader (used for a .gltf's .bin) reports progress with the browser's
// ProgressEvent, which node 20 lacks.
if (typeof globalThis.ProgressEvent === 'undefined') {
	globalThis.ProgressEvent = class ProgressEvent extends Event {
		constructor(type, init = {}) {
			super(type);
			this.lengthComputable = Boolean(init.lengthComputable);
			this.loaded = init.loaded || 0;
			this.total = init.total || 0;
		}
	};
}
const manager = new THREE.LoadingManager();
manager.setURLModifier((url) => {
	if (url.startsWith('data:')) return url;
	const p = decodeURIComponent(url);
	return 'data:application/octet-stream;base64,' + readFileSync(p).toString('base64');
});
const loader = new GLTFLoader(manager);
const bytes = readFileSync(file);
const data = file.toLowerCase().endsWith('.gltf') ? bytes.toString('utf8') : bytes.buffer.slice(bytes.byteOffset, bytes.byteOffset + bytes.byteLength);
let gltf;
try {
	gltf = await new Promise((resolve, reject) => loader.parse(data, path.dirname(path.resolve(file)) + '/', resolve, reject));
} catch (e) {
	fail([...captured, `GLTFLoader failed: ${e && e.stack ? e.stack : e}`]);
}
if (captured.length) fail(captured);

const scene = gltf.scene;
const nodeOf = new Map();  // glTF node index -> Object3D
scene.traverse((o) => {
	const a = gltf.parser.associations.get(o);
	if (a && a.nodes !== undefined && !nodeOf.has(a.nodes)) nodeOf.set(a.nodes, o);
});
const indexOf = new Map([...nodeOf].map(([i, o]) => [o, i]));
const problems = [];
const nodeCount = (gltf.parser.json.nodes || []).length;
for (let i = 0; i < nodeCount; ++i) if (!nodeOf.has(i)) problems.push(`glTF node ${i} has no three.js object`);

let mixer = null, action = null, clip = null;
if (gltf.animations.length) {
	clip = gltf.animations[0];
	mixer = new THREE.AnimationMixer(scene);
	action = mixer.clipAction(clip);
	action.setLoop(THREE.LoopOnce, 1);
	action.clampWhenFinished = true;
	action.play();
}
const keyTimes = clip && clip.tracks.length ? Array.from(clip.tracks[0].times) : [];
for (const s of samples) {
	if (s.key !== undefined) {
		if (s.key >= keyTimes.length && !(s.key === 0 && keyTimes.length === 0))
			problems.push(`key ${s.key} requested, the clip has ${keyTimes.length} keys`);
		s.time = keyTimes.length ? keyTimes[Math.min(s.key, keyTimes.length - 1)] : 0;
	}
}
if (problems.length) fail(problems);

let skinned = null;
scene.traverse((o) => {
	if (o.isSkinnedMesh && !skinned) skinned = o;
});

const nodes = [...nodeOf.keys()].sort((a, b) => a - b).map((i) => {
	const o = nodeOf.get(i);
	return { index: i, name: o.name, type: o.type, parent: indexOf.has(o.parent) ? indexOf.get(o.parent) : -1, positions: [] };
});
const skin = skinned
	? { name: skinned.name, bones: skinned.skeleton.bones.length, vertexCount: skinned.geometry.attributes.position.count, stride, vertices: [] }
	: null;
const v = new THREE.Vector3();
for (const s of samples) {
	if (mixer) {
		action.reset();
		mixer.setTime(s.time);
	}
	scene.updateMatrixWorld(true);
	for (const n of nodes) {
		nodeOf.get(n.index).getWorldPosition(v);
		n.positions.push([v.x, v.y, v.z]);
	}
	if (skin && stride > 0) {
		skinned.skeleton.update();
		const out = [];
		for (let i = 0; i < skin.vertexCount; i += stride) {
			skinned.getVertexPosition(i, v);
			v.applyMatrix4(skinned.matrixWorld);
			out.push([v.x, v.y, v.z]);
		}
		skin.vertices.push(out);
	}
}
if (captured.length) fail(captured);

const threeVersion = JSON.parse(readFileSync(new URL('./node_modules/three/package.json', import.meta.url), 'utf8')).version;
process.stdout.write(JSON.stringify({
	three: threeVersion,
	animations: gltf.animations.length,
	clip: clip ? { name: clip.name, duration: clip.duration, tracks: clip.tracks.map((t) => t.name) } : null,
	keyTimes,
	sampleTimes: samples.map((s) => s.time),
	nodes,
	skinned: skin,
}) + '\n');
