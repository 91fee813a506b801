// Runs the Khronos glTF-Validator on each asset named on the command line.
//
//   GLTF_VALIDATOR_DIR=DIR node tests/validate_samples.mjs FILE.gltf|FILE.glb ...
//
// DIR is the npm prefix holding node_modules/gltf-validator (validate_samples.sh
// installs it). Prints per-file counts of errors, warnings, infos and hints and
// every error message (warnings and infos too, by their codes); exits 1 if any
// file has errors, 2 if the validator cannot be loaded or a file cannot be read.
import { createRequire } from 'node:module';
import { readFile } from 'node:fs/promises';
import path from 'node:path';

const validatorDir = process.env.GLTF_VALIDATOR_DIR;
if (!validatorDir) {
  console.error('validate_samples.mjs: set GLTF_VALIDATOR_DIR to the npm prefix holding gltf-validator.');
  process.exit(2);
}

let validator;
try {
  const require = createRequire(path.join(path.resolve(validatorDir), 'node_modules', 'index.js'));
  validator = require('gltf-validator');
} catch (e) {
  console.error(`validate_samples.mjs: cannot load gltf-validator from ${validatorDir}: ${e.message}`);
  process.exit(2);
}

const severityNames = ['error', 'warning', 'info', 'hint'];

async function validateFile(file) {
  const bytes = new Uint8Array(await readFile(file));
  const dir = path.dirname(file);
  return validator.validateBytes(bytes, {
    uri: path.basename(file),
    maxIssues: 0, // no limit
    externalResourceFunction: async (uri) => {
      // Resources live next to the asset; uris are percent-encoded relative paths.
      const resource = path.resolve(dir, decodeURIComponent(uri));
      try {
        return new Uint8Array(await readFile(resource));
      } catch (e) {
        throw new Error(`cannot read ${resource}: ${e.message}`);
      }
    },
  });
}

const files = process.argv.slice(2);
if (files.length === 0) {
  console.error('usage: node tests/validate_samples.mjs FILE.gltf|FILE.glb ...');
  process.exit(2);
}

let failed = 0;
let unreadable = 0;
for (const file of files) {
  let report;
  try {
    report = await validateFile(file);
  } catch (e) {
    console.log(`${file}: could not be validated: ${e.message ?? e}`);
    unreadable += 1;
    continue;
  }
  const issues = report.issues;
  const status = issues.numErrors > 0 ? 'FAIL' : 'ok';
  console.log(`${file}: ${status}: ${issues.numErrors} errors, ${issues.numWarnings} warnings, ` +
              `${issues.numInfos} infos, ${issues.numHints} hints`);
  for (const m of issues.messages) {
    const where = m.pointer ? ` at ${m.pointer}` : '';
    console.log(`  ${severityNames[m.severity] ?? m.severity}: ${m.code}${where}: ${m.message}`);
  }
  if (issues.numErrors > 0) failed += 1;
}

if (unreadable > 0) process.exit(2);
process.exit(failed > 0 ? 1 : 0);
