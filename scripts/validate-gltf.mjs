#!/usr/bin/env node
// Validates glTF / GLB files with the Khronos glTF-Validator (npm package `gltf-validator`).
//
//   node scripts/validate-gltf.mjs [--json] FILE...
//
// The validator is looked up in .ci/node_modules (install it with
// `npm ci --prefix .ci`, as .ci/run does), then wherever Node would find it.
// Prints one line per file (errors, warnings, infos, hints) and every error and warning;
// with --json, the validator's full report of each file as one JSON object per line.
// Exit status: 0 when no file has an error, 1 when one has, 2 when the validator or a file
// cannot be loaded.
import { readFileSync } from "node:fs";
import { createRequire } from "node:module";
import { basename, dirname, join } from "node:path";
import { fileURLToPath } from "node:url";

const here = dirname(fileURLToPath(import.meta.url));
const require = createRequire(import.meta.url);

function loadValidator() {
  const places = [join(here, "..", ".ci", "node_modules"), process.cwd()];
  for (const p of places) {
    try {
      return require(require.resolve("gltf-validator", { paths: [p] }));
    } catch {
      // try the next place
    }
  }
  console.error("validate-gltf: the npm package gltf-validator is not installed; run: npm ci --prefix .ci");
  process.exit(2);
}

const args = process.argv.slice(2);
const json = args.includes("--json");
const files = args.filter((a) => a !== "--json");
if (files.length === 0) {
  console.error("usage: node scripts/validate-gltf.mjs [--json] FILE...");
  process.exit(2);
}

const validator = loadValidator();
let failed = false;
for (const file of files) {
  let bytes;
  try {
    bytes = new Uint8Array(readFileSync(file));
  } catch (e) {
    console.error(`validate-gltf: cannot read ${file}: ${e.message}`);
    process.exit(2);
  }
  const report = await validator.validateBytes(bytes, { uri: basename(file), maxIssues: 200 });
  const is = report.issues;
  if (json) {
    console.log(JSON.stringify(report));
  } else {
    console.log(
      `${file}: ${is.numErrors} errors, ${is.numWarnings} warnings, ${is.numInfos} infos, ${is.numHints} hints ` +
        `(validator ${report.validatorVersion})`,
    );
    for (const m of is.messages) {
      if (m.severity <= 1) {
        const level = m.severity === 0 ? "error" : "warning";
        console.log(`  ${level} ${m.code} at ${m.pointer ?? m.offset ?? "?"}: ${m.message}`);
      }
    }
  }
  if (is.numErrors > 0) failed = true;
}
process.exit(failed ? 1 : 0);
