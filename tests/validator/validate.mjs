#!/usr/bin/env node
// Owns: running the pinned Khronos glTF-Validator (npm `gltf-validator`, exact version in
// package.json / package-lock.json) over files for gltf-resample's tests.
//
// Usage: node tests/validator/validate.mjs FILE [FILE...]
//        node tests/validator/validate.mjs --version
//
// For each FILE, in argument order, prints one JSON line on stdout:
//   {"file": FILE, "errors": [{"code","pointer","message"}...], "warnings": [...],
//    "infos": N, "hints": N}
// External resources (.bin, images) are loaded relative to FILE through the validator's
// externalResourceFunction; a missing or unreadable resource is rejected there, so the
// validator reports it as an issue (e.g. IO_ERROR) instead of this script crashing.
// Issues are unlimited (maxIssues: 0) so callers can compare counts.
//
// Exit status: 0 when every file could be validated (whatever issues it has);
//              2 on a usage error or internal failure (unreadable input, validator
//                rejection); the message goes to stderr, lines for the files that did
//                validate are still printed.

import { createRequire } from 'node:module';
import { readFile } from 'node:fs/promises';
import path from 'node:path';

const require = createRequire(import.meta.url);
let validator;
try {
  validator = require('gltf-validator');
} catch (e) {
  process.stderr.write(
    `validate.mjs: cannot load gltf-validator (run \`npm ci --prefix tests/validator\`): ${e.message}\n`,
  );
  process.exit(2);
}

const SEVERITY_ERROR = 0;
const SEVERITY_WARNING = 1;

function issue(m) {
  let pointer = m.pointer ?? null;
  if (pointer === null && typeof m.offset === 'number') pointer = `@${m.offset}`;
  return { code: m.code, pointer, message: m.message };
}

async function validateFile(file) {
  const full = path.resolve(file);
  const bytes = await readFile(full);
  const dir = path.dirname(full);
  const report = await validator.validateBytes(new Uint8Array(bytes), {
    uri: path.basename(full),
    maxIssues: 0,
    writeTimestamp: false,
    externalResourceFunction: async (uri) => {
      let rel;
      try {
        rel = decodeURIComponent(uri);
      } catch {
        rel = uri;
      }
      try {
        return new Uint8Array(await readFile(path.resolve(dir, rel)));
      } catch (err) {
        // A rejection is how the validator learns the resource is absent; it reports it.
        throw err.message ?? String(err);
      }
    },
  });
  const messages = report.issues?.messages ?? [];
  return {
    file,
    errors: messages.filter((m) => m.severity === SEVERITY_ERROR).map(issue),
    warnings: messages.filter((m) => m.severity === SEVERITY_WARNING).map(issue),
    infos: report.issues?.numInfos ?? 0,
    hints: report.issues?.numHints ?? 0,
  };
}

async function main(args) {
  if (args.length === 1 && args[0] === '--version') {
    process.stdout.write(`${validator.version()}\n`);
    return 0;
  }
  if (args.length === 0 || args.some((a) => a === '-h' || a === '--help')) {
    process.stderr.write('usage: node tests/validator/validate.mjs FILE [FILE...] | --version\n');
    return 2;
  }
  let status = 0;
  for (const file of args) {
    try {
      const line = await validateFile(file);
      process.stdout.write(`${JSON.stringify(line)}\n`);
    } catch (err) {
      process.stderr.write(`validate.mjs: ${file}: ${err?.message ?? String(err)}\n`);
      status = 2;
    }
  }
  return status;
}

main(process.argv.slice(2)).then(
  (code) => {
    process.exitCode = code;
  },
  (err) => {
    process.stderr.write(`validate.mjs: internal error: ${err?.stack ?? String(err)}\n`);
    process.exitCode = 2;
  },
);
