// Runs the Khronos glTF-Validator on each file named: prints one line per
// file, "FILE: E errors, W warnings, I infos, H hints", then every error and
// warning.  Exit status 1 when any file has an error or a warning, 2 when the
// validator cannot be loaded.  usage: node validate.mjs NODE_MODULES FILE...
import { readFileSync } from 'node:fs';
import { createRequire } from 'node:module';
import { join, resolve } from 'node:path';

const [modules, ...files] = process.argv.slice(2);
let validator;
try {
    validator = createRequire(join(resolve(modules), 'x.js'))('gltf-validator');
} catch (e) {
    console.error(`cannot load gltf-validator from ${modules}: ${e.message}`);
    process.exit(2);
}
let bad = 0;
for (const file of files) {
    const report = await validator.validateBytes(new Uint8Array(readFileSync(file)), {
        uri: file,
        maxIssues: 0,
        externalResourceFunction: () => Promise.reject(new Error('no external resources expected')),
    });
    const n = report.issues;
    console.log(`${file}: ${n.numErrors} errors, ${n.numWarnings} warnings, ${n.numInfos} infos, ${n.numHints} hints`);
    for (const m of n.messages)
        if (m.severity <= 1) console.log(`  ${m.severity ? 'warning' : 'error'} ${m.code} at ${m.pointer}: ${m.message}`);
    if (n.numErrors || n.numWarnings) bad = 1;
}
process.exit(bad);
