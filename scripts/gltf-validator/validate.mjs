// SPDX-License-Identifier: GPL-3.0-or-later
// Validates a glTF binary with the Khronos glTF-Validator (a library, not a
// command): prints its report's counts and messages as JSON, and exits 0
// only when it has no error and no warning.
//   node scripts/gltf-validator/validate.mjs MODEL.glb
import { readFile } from 'node:fs/promises';
import validator from 'gltf-validator';

const path = process.argv[2];
if (!path) {
  console.error('usage: node validate.mjs MODEL.glb');
  process.exit(2);
}
const report = await validator.validateBytes(new Uint8Array(await readFile(path)), {
  uri: path,
  maxIssues: 100,
});
const { numErrors, numWarnings, numInfos, numHints, messages } = report.issues;
console.log(JSON.stringify({ numErrors, numWarnings, numInfos, numHints, messages, info: report.info }, null, 2));
process.exit(numErrors === 0 && numWarnings === 0 ? 0 : 1);
