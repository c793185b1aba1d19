// validate_gltf.mjs: runs the Khronos glTF Validator on each file given; fails on any
// error or warning (infos and hints are printed, not fatal). Exits 77 (ctest skip) when
// the gltf-validator package is not installed (scripts/node-deps.sh installs it).
import fs from 'fs';
import path from 'path';
import {createRequire} from 'module';
import {fileURLToPath} from 'url';

const here = path.dirname(fileURLToPath(import.meta.url));
const require = createRequire(path.join(here, '..', '..', 'tools', 'node', 'package.json'));
let validator;
try {
  validator = require('gltf-validator');
} catch (e) {
  console.log('SKIP: gltf-validator not installed (run scripts/node-deps.sh)');
  process.exit(77);
}
const files = process.argv.slice(2);
if (files.length === 0) {
  console.error('usage: node validate_gltf.mjs FILE.glb...');
  process.exit(2);
}
let failed = 0;
for (const f of files) {
  let bytes;
  try {
    bytes = new Uint8Array(fs.readFileSync(f));
  } catch (e) {
    console.error(`${f}: cannot read: ${e.message}`);
    failed++;
    continue;
  }
  const report = await validator.validateBytes(bytes, {uri: f, maxIssues: 200});
  const n = report.issues;
  console.log(`${f}: ${n.numErrors} errors, ${n.numWarnings} warnings, ${n.numInfos} infos, ${n.numHints} hints`);
  for (const m of n.messages) {
    const sev = ['error', 'warning', 'info', 'hint'][m.severity] || m.severity;
    console.log(`  ${sev} ${m.code} ${m.pointer || ''} ${m.message}`);
  }
  if (n.numErrors > 0 || n.numWarnings > 0) failed++;
}
process.exit(failed ? 1 : 0);
