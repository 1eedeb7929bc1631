// The Khronos glTF validator (npm `gltf-validator`) on one .glb or .gltf file, under node:
//   node gltf_validate.mjs FILE
// prints the validator's report (JSON) on stdout and exits 0 when it has no errors, 1 when it has,
// 2 when the validator could not run (bad arguments, unreadable file, undetectable format).
// The package is found through PENUMBRA_NODE_MODULES (build.sh installs it under
// build/node/node_modules).
import fs from 'node:fs';
import path from 'node:path';
import { createRequire } from 'node:module';

function fail(message) {
  process.stderr.write(`gltf_validate: ${message}\n`);
  process.exit(2);
}

const modules = process.env.PENUMBRA_NODE_MODULES;
if (!modules || !fs.existsSync(path.join(modules, 'gltf-validator', 'package.json')))
  fail('set PENUMBRA_NODE_MODULES to a node_modules directory holding gltf-validator');
const validator = createRequire(import.meta.url)(path.join(modules, 'gltf-validator'));

const file = process.argv[2];
if (!file || process.argv.length > 3) fail('usage: gltf_validate.mjs FILE');
let bytes;
try {
  bytes = fs.readFileSync(file);
} catch (e) {
  fail(`cannot read ${file}: ${e.message}`);
}
let report;
try {
  // maxIssues 0: report every issue, not the first hundred.
  report = await validator.validateBytes(new Uint8Array(bytes), {
    uri: path.basename(file),
    maxIssues: 0,
  });
} catch (e) {
  fail(`${file}: ${e}`);
}
process.stdout.write(JSON.stringify(report) + '\n');
process.exitCode = report.issues.numErrors > 0 ? 1 : 0;
