// Reads a BVH file with three.js's BVHLoader and prints the world position of
// every bone at the requested frames, for tests/interop_bvh.cpp.
//
//   node bvh_positions.mjs FILE.bvh FRAME [FRAME ...]
//
// Output (stdout, one JSON object):
//   {"three": "0.187.0", "frames": N, "frameTime": s,
//    "bones": [{"name": ..., "parent": index or -1, "endSite": bool,
//               "positions": [[x,y,z] per requested frame]}]}
// Bones are in three.js's order, which is the file's depth-first declaration
// order; End Sites are bones named "ENDSITE" without animation tracks.
//
// The pose of frame k is set by an AnimationMixer playing result.clip at the
// key time of frame k (LoopOnce, clamped, so the last frame is not wrapped to
// the first); the script then checks that every bone's position equals the
// key values of frame k exactly and its quaternion to 1e-6 (three.js
// renormalises the float32 key), i.e. that no interpolation happened.
//
// Any console.error / console.warn (BVHLoader reports problems that way and
// keeps going), an exception, or a mixer result off the keys makes the script
// print the messages to stderr and exit 1. Usage errors exit 2.

import { readFileSync } from 'node:fs';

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

const [file, ...frameArgs] = process.argv.slice(2);
if (!file || frameArgs.length === 0) fail(['usage: node bvh_positions.mjs FILE.bvh FRAME [FRAME ...]'], 2);
const frames = frameArgs.map((s) => {
	if (!/^\d+$/.test(s)) fail([`bad frame index "${s}"`], 2);
	return Number(s);
});

let THREE, BVHLoader;
try {
	THREE = await import('three');
	({ BVHLoader } = await import('three/examples/jsm/loaders/BVHLoader.js'));
} catch (e) {
	fail([`cannot load three.js (run scripts/setup.sh, which runs npm ci in tests/js): ${e.stack || e}`]);
}

const problems = [];
let result;
try {
	result = new BVHLoader().parse(readFileSync(file, 'utf8'));
} catch (e) {
	problems.push(`BVHLoader threw: ${e.stack || e}`);
}
if (captured.length || problems.length) fail([...captured, ...problems]);

const bones = result.skeleton.bones;
const root = bones[0];
const clip = result.clip;

// Tracks by bone name: BVHLoader makes "<name>.position" and "<name>.quaternion".
const tracks = new Map();
for (const t of clip.tracks) {
	const dot = t.name.lastIndexOf('.');
	const name = t.name.slice(0, dot), prop = t.name.slice(dot + 1);
	if (!tracks.has(name)) tracks.set(name, {});
	tracks.get(name)[prop] = t;
}
const names = new Set();
const info = bones.map((b) => {
	const t = tracks.get(b.name);
	const endSite = t === undefined;
	if (endSite && b.name !== 'ENDSITE') problems.push(`bone "${b.name}" has no animation tracks`);
	if (!endSite) {
		if (names.has(b.name)) problems.push(`duplicate bone name "${b.name}" (tracks would bind to one of them)`);
		names.add(b.name);
		if (!t.position || !t.quaternion) problems.push(`bone "${b.name}" lacks a position or quaternion track`);
	}
	return { bone: b, tracks: t, endSite };
});
const firstTrack = clip.tracks[0];
const keyCount = firstTrack ? firstTrack.times.length : 0;
for (const t of clip.tracks)
	if (t.times.length !== keyCount) problems.push(`track ${t.name} has ${t.times.length} keys, expected ${keyCount}`);
for (const k of frames)
	if (k >= keyCount) problems.push(`frame ${k} requested, the clip has ${keyCount} keys`);
if (problems.length) fail(problems);

const mixer = new THREE.AnimationMixer(root);
const action = mixer.clipAction(clip);
action.setLoop(THREE.LoopOnce, 1);
action.clampWhenFinished = true;
action.play();

const out = info.map(({ bone, endSite }) => ({
	name: bone.name,
	parent: bones.indexOf(bone.parent),
	endSite,
	positions: [],
}));
const v = new THREE.Vector3();
for (const k of frames) {
	action.reset();
	mixer.setTime(firstTrack.times[k]);
	for (const { bone, tracks: t, endSite } of info) {
		if (endSite) continue;
		const p = t.position.values, q = t.quaternion.values;
		// Positions must be the key exactly. Quaternions may differ from the
		// (float32) key by the renormalisation of Quaternion.slerpFlat's
		// short-arc path, which runs even at interpolation weight 0.
		const qd = Math.max(
			Math.abs(bone.quaternion.x - q[4 * k]), Math.abs(bone.quaternion.y - q[4 * k + 1]),
			Math.abs(bone.quaternion.z - q[4 * k + 2]), Math.abs(bone.quaternion.w - q[4 * k + 3]));
		const hit =
			bone.position.x === p[3 * k] && bone.position.y === p[3 * k + 1] && bone.position.z === p[3 * k + 2] &&
			qd <= 1e-6;
		if (!hit)
			problems.push(`frame ${k}: the mixer pose of "${bone.name}" is not the key of that frame ` +
				`(position ${bone.position.toArray()} vs key ${Array.from(p.slice(3 * k, 3 * k + 3))}, ` +
				`quaternion off by ${qd})`);
	}
	if (problems.length) fail(problems);
	root.updateMatrixWorld(true);
	info.forEach(({ bone }, i) => {
		bone.getWorldPosition(v);
		out[i].positions.push([v.x, v.y, v.z]);
	});
}
if (captured.length) fail(captured);

const threeVersion = JSON.parse(readFileSync(new URL('./node_modules/three/package.json', import.meta.url), 'utf8')).version;
const frameTime = keyCount > 1 ? firstTrack.times[1] - firstTrack.times[0] : 0;
process.stdout.write(JSON.stringify({ three: threeVersion, revision: THREE.REVISION, frames: keyCount, frameTime, bones: out }) + '\n');
