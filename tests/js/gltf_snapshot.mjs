// A picture of an exported .glb as three.js shows it in a browser: serves
// gltf_snapshot.html, three.js (from node_modules) and the file on
// 127.0.0.1, and has headless Chromium (Debian `chromium`, WebGL on
// SwiftShader) screenshot the page. Not part of the test suite (Chromium is
// a large install); for looking at the mesh.
//
//   node tests/js/gltf_snapshot.mjs FILE.glb OUT.png [--time S] [--view front|side|top] [--zoom Z] [--focus NODE] [--size WxH]
//
// Exit 0 when the page reported "done" and OUT.png was written; 1 otherwise
// (the page's error or Chromium's output is printed); 2 on usage.

import { createServer } from 'node:http';
import { readFileSync, existsSync, statSync, rmSync, mkdtempSync } from 'node:fs';
import { spawn } from 'node:child_process';
import { tmpdir } from 'node:os';
import path from 'node:path';

const here = path.dirname(new URL(import.meta.url).pathname);
const args = process.argv.slice(2);
const positional = [];
let time = 0, view = 'front', size = '800,600', zoom = 1, focus = '';
while (args.length) {
	const a = args.shift();
	if (a === '--time') time = Number(args.shift());
	else if (a === '--view') view = args.shift();
	else if (a === '--zoom') zoom = Number(args.shift());
	else if (a === '--focus') focus = String(args.shift());
	else if (a === '--size') size = String(args.shift()).replace('x', ',');
	else positional.push(a);
}
const [model, out] = positional;
if (!model || !out || !Number.isFinite(time) || !(zoom > 0) || !/^\d+,\d+$/.test(size)) {
	console.error('usage: node gltf_snapshot.mjs FILE.glb OUT.png [--time S] [--view front|side|top] [--zoom Z] [--focus NODE] [--size WxH]');
	process.exit(2);
}
const chromium = ['/usr/bin/chromium', '/usr/bin/chromium-browser'].find((p) => existsSync(p));
if (!chromium) {
	console.error('chromium is not installed (apt-get install chromium)');
	process.exit(1);
}

const threeRoot = path.join(here, 'node_modules', 'three');
const types = { '.js': 'text/javascript', '.html': 'text/html', '.glb': 'model/gltf-binary' };
let reported = null;
const server = createServer((req, res) => {
	const url = new URL(req.url, 'http://localhost');
	let file = null;
	if (url.pathname === '/' || url.pathname === '/index.html') file = path.join(here, 'gltf_snapshot.html');
	else if (url.pathname === '/model') file = path.resolve(model);
	else if (url.pathname.startsWith('/three/')) {
		file = path.join(threeRoot, path.normalize(url.pathname.slice('/three/'.length)));
		if (!file.startsWith(threeRoot)) file = null;
	} else if (url.pathname === '/report') {
		reported = url.searchParams.get('title');
	}
	if (!file || !existsSync(file) || !statSync(file).isFile()) {
		res.writeHead(404);
		res.end();
		return;
	}
	res.writeHead(200, { 'content-type': types[path.extname(file)] || 'application/octet-stream' });
	res.end(readFileSync(file));
});
await new Promise((resolve) => server.listen(0, '127.0.0.1', resolve));
const port = server.address().port;

const profile = mkdtempSync(path.join(tmpdir(), 'rosemotion-snapshot-'));
const outPath = path.resolve(out);
rmSync(outPath, { force: true });
const pageUrl = `http://127.0.0.1:${port}/?t=${time}&view=${encodeURIComponent(view)}&zoom=${zoom}&focus=${encodeURIComponent(focus)}&w=${size.split(',')[0]}&h=${size.split(',')[1]}`;
const chrome = spawn(chromium, [
	'--headless', '--no-sandbox', '--disable-gpu-sandbox', '--use-angle=swiftshader', '--enable-unsafe-swiftshader',
	'--hide-scrollbars', '--no-first-run', '--no-default-browser-check', `--user-data-dir=${profile}`,
	`--window-size=${size}`, '--virtual-time-budget=20000', '--run-all-compositor-stages-before-draw',
	`--screenshot=${outPath}`, '--dump-dom', pageUrl,
], { stdio: ['ignore', 'pipe', 'pipe'] });
let stdout = '', stderr = '';
chrome.stdout.on('data', (d) => { stdout += d; });
chrome.stderr.on('data', (d) => { stderr += d; });
const timer = setTimeout(() => chrome.kill('SIGKILL'), 120000);
const code = await new Promise((resolve) => chrome.on('close', resolve));
clearTimeout(timer);
server.close();
rmSync(profile, { recursive: true, force: true });

const title = (stdout.match(/<title>([^<]*)<\/title>/) || [])[1] || '';
const ok = code === 0 && /^done/.test(title) && existsSync(outPath);
if (!ok) {
	console.error(`snapshot failed (chromium exit ${code}, page title "${title}")`);
	console.error(stdout.slice(0, 4000));
	console.error(stderr.slice(-4000));
	process.exit(1);
}
console.log(`${outPath}: ${title} (${view} view, ${size.replace(',', 'x')})`);
