// textures_test.mjs: the web page draws a pack's base-colour textures (TEXR), and a bad
// texture record gives a warning and the flat colour, never a broken page.
//
//   node tests/web/textures_test.mjs --bake puppet-bake --manifest tests/bake/data/knight.bake.yaml
//        --sm content/puppet/traces/locomotion_only.sm.yaml --site build-web/site --work DIR
//
// The KayKit Knight (../shared/data; skip 77 without it) is baked, served with the page by a
// small static server on 127.0.0.1 (http://localhost-style origins are secure contexts) and
// shown in the desktop mode of Debian's chromium (software WebGL2). Its meshes have UVs and
// no vertex colours: untextured they are all the material beige; textured (its atlas) the
// cape is red and the armour grey. Checked:
//   good     one texture decoded (ppPage.state().textures), no warning, and the puppet's
//            pixels include the atlas' red (r > 1.8 g and 1.8 b), which the beige (0.85,
//            0.72, 0.55) never gives, and fewer beige pixels than the untextured pages;
//   bad dims the record's width patched (CRCs recomputed, so the pack loads): the page
//            warns "decodes to ... its record says ..." and draws the beige (no red);
//   bad size the record's png_size past the section's end: "does not fit" and beige.
// Exit 0 / 1 / 77 (skip).
import { spawnSync } from 'node:child_process';
import fs from 'node:fs';
import http from 'node:http';
import path from 'node:path';
import { createRequire } from 'node:module';

const args = {};
for (let i = 2; i < process.argv.length; i += 2) args[process.argv[i].replace(/^--/, '')] = process.argv[i + 1];
for (const k of ['bake', 'manifest', 'sm', 'site', 'work'])
  if (!args[k]) { console.error(`textures_test: --${k} is required`); process.exit(2); }
const nodeDir = path.resolve(path.dirname(new URL(import.meta.url).pathname), '../../tools/node');
const require = createRequire(path.join(nodeDir, 'package.json'));
let chromium;
try { ({ chromium } = require('playwright-core')); } catch { console.log('SKIP: playwright-core not installed (scripts/node-deps.sh)'); process.exit(77); }
const browserPath = ['/usr/bin/chromium', '/usr/bin/chromium-browser'].find((p) => fs.existsSync(p));
if (!browserPath) { console.log('SKIP: no chromium (apt-get install chromium)'); process.exit(77); }
if (!fs.existsSync(path.join(args.site, 'pp_web.wasm'))) { console.log(`SKIP: no web build in ${args.site} (make web)`); process.exit(77); }
const manifestText = fs.readFileSync(args.manifest, 'utf8');
const src = /source:\s*(\S+)/.exec(manifestText);
if (!src || !fs.existsSync(path.resolve(path.dirname(args.manifest), src[1]))) {
  console.log('SKIP: the Knight (../shared/data) is absent'); process.exit(77);
}

const work = args.work;
fs.rmSync(work, { recursive: true, force: true });
fs.mkdirSync(work, { recursive: true });
let failures = 0;
const check = (ok, what) => { console.log(`${ok ? 'ok' : 'FAIL'}: ${what}`); if (!ok) failures++; };

const packPath = path.join(work, 'knight.pack');
const br = spawnSync(args.bake, [args.manifest, '-o', packPath, '-j', '2', '-q'], { encoding: 'utf8', timeout: 280000 });
if (br.status !== 0) { console.log(`FAIL: puppet-bake exit ${br.status}: ${br.stderr}`); process.exit(1); }
const good = fs.readFileSync(packPath);

// ---- pack surgery: patch the TEXR section, then its CRC and the table's CRC ----
const CRC_TABLE = (() => {
  const t = new Uint32Array(256);
  for (let i = 0; i < 256; ++i) {
    let c = i;
    for (let k = 0; k < 8; ++k) c = c & 1 ? (c >>> 1) ^ 0x82f63b78 : c >>> 1;
    t[i] = c >>> 0;
  }
  return t;
})();
const crc32c = (b) => { let c = 0xffffffff; for (const x of b) c = CRC_TABLE[(c ^ x) & 0xff] ^ (c >>> 8); return (c ^ 0xffffffff) >>> 0; };
function texrEntry(buf) {
  const count = buf.readUInt32LE(32);
  for (let i = 0; i < count; ++i) {
    const e = 64 + 32 * i;
    if (buf.toString('latin1', e, e + 4) === 'TEXR') return { e, off: Number(buf.readBigUInt64LE(e + 8)), size: Number(buf.readBigUInt64LE(e + 16)) };
  }
  return null;
}
function patched(edit) {
  const buf = Buffer.from(good);
  const t = texrEntry(buf);
  edit(buf, t);
  buf.writeUInt32LE(crc32c(buf.subarray(t.off, t.off + t.size)), t.e + 24);
  const count = buf.readUInt32LE(32);
  buf.writeUInt32LE(crc32c(buf.subarray(64, 64 + 32 * count)), 40);
  return buf;
}
const t0 = texrEntry(good);
check(t0 && good.readUInt32LE(t0.off) === 1 && good.readUInt32LE(t0.off + 4) >= 1, `the Knight's pack has a TEXR section (${t0 ? t0.size : 0} bytes)`);
if (!t0) process.exit(1);
const files = {
  'knight.pack': good,
  'knight-dims.pack': patched((b, t) => b.writeUInt32LE(b.readUInt32LE(t.off + 8) + 1, t.off + 8)),  // width + 1
  'knight-size.pack': patched((b, t) => b.writeUInt32LE(t.size, t.off + 8 + 12)),                     // png past the end
  'loco.sm.yaml': fs.readFileSync(args.sm),
};

// ---- a static server: the site plus the packs ----
const types = { '.html': 'text/html', '.js': 'text/javascript', '.wasm': 'application/wasm' };
const server = http.createServer((req, res) => {
  const name = decodeURIComponent(new URL(req.url, 'http://x').pathname).replace(/^\/+/, '') || 'index.html';
  let body = files[name];
  if (!body && !name.includes('..') && fs.existsSync(path.join(args.site, name))) body = fs.readFileSync(path.join(args.site, name));
  if (!body) { res.writeHead(404); res.end('not found'); return; }
  res.writeHead(200, { 'Content-Type': types[path.extname(name)] || 'application/octet-stream' });
  res.end(body);
});
await new Promise((r) => server.listen(0, '127.0.0.1', r));
const base = `http://localhost:${server.address().port}/`;

// red and dark grey among the saturated-or-dark pixels of the puppet (the sky is pale, the floor mid grey)
function colours(png) {
  const img = decodePng(png);
  let red = 0, beige = 0;
  for (let i = 0; i < img.data.length; i += 4) {
    const r = img.data[i], g = img.data[i + 1], b = img.data[i + 2];
    if (r > 60 && r > 1.8 * g && r > 1.8 * b) red++;                                   // the cape
    if (r < 200 && b > 0.5 * r && r - b > 25 && r - g > 8 && g - b > 8) beige++;       // (0.85, 0.72, 0.55) lit, not the outline's yellow
  }
  return { red, beige };
}

const browser = await chromium.launch({ executablePath: browserPath, headless: true,
  timeout: 60000,
  args: ['--no-sandbox', '--use-angle=swiftshader', '--enable-unsafe-swiftshader', '--ignore-gpu-blocklist'] });
try {
  for (const [pack, expect] of [['knight.pack', 'good'], ['knight-dims.pack', /decodes to \d+ x \d+, its record says/],
                                 ['knight-size.pack', /does not fit in the TEXR section/]]) {
    const page = await browser.newPage({ viewport: { width: 640, height: 480 } });
    page.on('pageerror', (e) => console.log(`page error: ${e.message}`));
    await page.goto(`${base}index.html?pack=${pack}&sm=loco.sm.yaml&mode=desktop`);
    await page.waitForFunction(() => window.ppPage && (window.ppPage.state().frames > 20 || window.ppPage.state().error), null, { timeout: 60000 });
    // the textures decode off the first frame's path: wait until each is in or warned about
    await page.waitForFunction(() => { const s = window.ppPage.state(); return s.error || s.textures + s.warnings.length >= 1; }, null, { timeout: 30000 });
    await page.evaluate(() => new Promise((r) => requestAnimationFrame(() => requestAnimationFrame(r))));
    const st = await page.evaluate(() => window.ppPage.state());
    await page.evaluate(() => { document.getElementById('overlay').style.visibility = 'hidden'; });
    const png = await page.screenshot({ path: path.join(work, pack.replace('.pack', '.png')) });
    const c = colours(png);
    check(!st.error && st.meshes > 0, `${pack}: the page runs (${st.meshes} meshes${st.error ? `, error: ${st.error}` : ''})`);
    if (expect === 'good') {
      check(st.textures === 1 && st.warnings.length === 0, `${pack}: ${st.textures} texture decoded, warnings: ${JSON.stringify(st.warnings)}`);
      check(c.red > 1000 && c.red > 2 * c.beige, `${pack}: the atlas is drawn (${c.red} red pixels, ${c.beige} beige)`);
    } else {
      check(st.textures === 0 && st.warnings.some((w) => expect.test(w)), `${pack}: warned ${JSON.stringify(st.warnings)}`);
      check(c.red < 100 && c.beige > 3000, `${pack}: drawn in the flat colour (${c.red} red pixels, ${c.beige} beige)`);
    }
    await page.close();
  }
} finally {
  await browser.close();
  server.close();
}
console.log(failures ? `${failures} failed` : 'all passed');
process.exit(failures ? 1 : 0);

// A small PNG decoder (8-bit RGB/RGBA, non-interlaced: what chromium writes).
function decodePng(buf) {
  const zlib = require('node:zlib');
  let o = 8, width = 0, height = 0, ctype = 0;
  const idat = [];
  while (o < buf.length) {
    const len = buf.readUInt32BE(o), type = buf.toString('latin1', o + 4, o + 8);
    if (type === 'IHDR') { width = buf.readUInt32BE(o + 8); height = buf.readUInt32BE(o + 12); ctype = buf[o + 17]; }
    if (type === 'IDAT') idat.push(buf.subarray(o + 8, o + 8 + len));
    if (type === 'IEND') break;
    o += 12 + len;
  }
  const raw = zlib.inflateSync(Buffer.concat(idat)), bpp = ctype === 6 ? 4 : 3, stride = width * bpp;
  const data = new Uint8Array(width * height * 4), prev = new Uint8Array(stride), cur = new Uint8Array(stride);
  for (let y = 0; y < height; ++y) {
    const f = raw[y * (stride + 1)];
    for (let x = 0; x < stride; ++x) {
      const a = x >= bpp ? cur[x - bpp] : 0, b = prev[x], c = x >= bpp ? prev[x - bpp] : 0, v = raw[y * (stride + 1) + 1 + x];
      let p = v;
      if (f === 1) p = v + a; else if (f === 2) p = v + b; else if (f === 3) p = v + ((a + b) >> 1);
      else if (f === 4) { const pa = Math.abs(b - c), pb = Math.abs(a - c), pc = Math.abs(a + b - 2 * c); p = v + (pa <= pb && pa <= pc ? a : pb <= pc ? b : c); }
      cur[x] = p & 255;
    }
    for (let x = 0; x < width; ++x) {
      data[(y * width + x) * 4] = cur[x * bpp]; data[(y * width + x) * 4 + 1] = cur[x * bpp + 1];
      data[(y * width + x) * 4 + 2] = cur[x * bpp + 2]; data[(y * width + x) * 4 + 3] = bpp === 4 ? cur[x * bpp + 3] : 255;
    }
    prev.set(cur);
  }
  return { width, height, data };
}
