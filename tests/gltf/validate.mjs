// Validates glTF files with the Khronos glTF Validator (the npm package
// `gltf-validator`), the reference checker of glTF 2.0.
//
//   node tests/gltf/validate.mjs VALIDATOR_DIR FILE.gltf|FILE.glb ...
//
// VALIDATOR_DIR is the folder npm installed the package into (its
// `node_modules/gltf-validator`). For each file, one line on stdout:
//
//   SKELC_GLTF {"file": F, "errors": E, "warnings": W, "infos": I, "hints": H, "issues": [...]}
//
// with the messages of every error and warning. Exits 0 when every file was
// read, whatever it holds (tests/gltf.rs judges the counts); 1 when a file
// could not be validated at all.
import { readFileSync } from "node:fs";
import { createRequire } from "node:module";
import { join } from "node:path";

const [dir, ...files] = process.argv.slice(2);
const require = createRequire(join(dir, "package.json"));
const validator = require("gltf-validator");

let failed = false;
for (const file of files) {
    try {
        const report = await validator.validateBytes(new Uint8Array(readFileSync(file)), {
            uri: file,
            maxIssues: 100,
        });
        const issues = report.issues;
        const listed = issues.messages
            .filter((m) => m.severity <= 1)
            .map((m) => `${m.code} ${m.pointer ?? ""}: ${m.message}`);
        console.log("SKELC_GLTF " + JSON.stringify({
            file,
            errors: issues.numErrors,
            warnings: issues.numWarnings,
            infos: issues.numInfos,
            hints: issues.numHints,
            issues: listed,
            info: issues.messages.filter((m) => m.severity > 1).map((m) => `${m.code} ${m.pointer ?? ""}: ${m.message}`),
        }));
    } catch (error) {
        console.error(`${file}: the validator could not read it: ${error}`);
        failed = true;
    }
}
process.exit(failed ? 1 : 0);
