// node run_gltf_validator.js VALIDATOR_DIR FILE: prints Khronos glTF-Validator's JSON report of
// FILE (all issues, no timestamp). Exit 2 when the validator cannot run.
'use strict';
const fs = require('fs');
const path = require('path');
const [dir, file] = process.argv.slice(2);
let validator;
try {
  validator = require(path.join(dir, 'node_modules', 'gltf-validator'));
} catch (e) {
  console.error(`gltf-validator not found under ${dir}: ${e.message}`);
  process.exit(2);
}
validator.validateBytes(new Uint8Array(fs.readFileSync(file)), {
  uri: path.basename(file),
  maxIssues: 0,
  writeTimestamp: false,
}).then((report) => {
  console.log(JSON.stringify(report, null, 2));
}, (error) => {
  console.error(`gltf-validator failed: ${error}`);
  process.exit(2);
});
