// ctest's entry (label browser): runs every *.test.mjs here with node --test, one file at a time.
// Exit 77 (ctest: skipped) when playwright-core is not installed (scripts/browser-test-deps.sh)
// or Node.js is too old for it.
import {spawnSync} from 'node:child_process';
import {readdirSync} from 'node:fs';
import {createRequire} from 'node:module';
import {dirname, join} from 'node:path';
import {fileURLToPath} from 'node:url';

const here = dirname(fileURLToPath(import.meta.url));
// playwright-core (package-lock.json) needs Node.js 20 or later: an older node skips, not fails.
const nodeMajor = Number(process.versions.node.split('.')[0]);
if (nodeMajor < 20) {
    console.error(
        `skipped: Node.js ${process.versions.node} is older than 20, which playwright-core needs`);
    process.exit(77);
}
try {
    createRequire(join(here, 'package.json')).resolve('playwright-core');
} catch {
    console.error(
        'skipped: playwright-core is not installed in tests/browser (run scripts/browser-test-deps.sh)');
    process.exit(77);
}
const files =
    readdirSync(here).filter((f) => f.endsWith('.test.mjs')).sort().map((f) => join(here, f));
const r =
    spawnSync(process.execPath, ['--test', '--test-concurrency=1', ...files], {stdio: 'inherit'});
process.exit(r.status ?? 1);
