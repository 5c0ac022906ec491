// A hostile web page against `saco serve` in a real browser (docs/viewer.md, "Threat model"):
// a page of another origin tries to upload a map, run a plan and read a map; a page reached
// through DNS rebinding (a foreign name resolved to 127.0.0.1 by Chromium's host resolver rules)
// tries the same from what the browser thinks is the server's own origin. Every attempt must be
// refused by the server itself (403), not only hidden from the page by the browser.
import {strict as assert} from 'node:assert';
import {createServer} from 'node:http';
import {after, before, test} from 'node:test';
import {chromium} from 'playwright-core';
import {startServer} from './lib.mjs';

let server, browser, hostile, hostilePort, sacoPort;

// The page a hostile site serves: each attempt records what the page could see.
const hostilePage = (target) => `<!doctype html><meta charset="utf-8"><title>hostile</title>
<script>
window.results = {};
const target = ${JSON.stringify(target)};
async function attempt(name, f) {
    try { window.results[name] = await f(); } catch (e) { window.results[name] = 'error: ' + e.name; }
}
window.done = (async () => {
    // Requests a page may send to any site without asking first (no CORS preflight).
    await attempt('upload', async () => (await fetch(target + 'api/maps?name=evil.txt',
        {method: 'POST', mode: 'no-cors', headers: {'Content-Type': 'text/plain'},
         body: '0 0\\n0 0\\n'})).type);
    await attempt('plan_text', async () => (await fetch(target + 'api/plan',
        {method: 'POST', mode: 'no-cors', headers: {'Content-Type': 'text/plain'},
         body: JSON.stringify({map: 'paper/paper20_recon.txt'})})).type);
    await attempt('plan_form', async () => (await fetch(target + 'api/plan',
        {method: 'POST', mode: 'no-cors',
         headers: {'Content-Type': 'application/x-www-form-urlencoded'}, body: 'a=1'})).type);
    // A JSON plan needs a preflight, which the server does not grant.
    await attempt('plan_json', async () => (await fetch(target + 'api/plan',
        {method: 'POST', headers: {'Content-Type': 'application/json'},
         body: JSON.stringify({map: 'paper/paper20_recon.txt'})})).status);
    // Reading a map.
    await attempt('read_map', async () => {
        const r = await fetch(target + 'api/maps/paper/paper20_recon.txt');
        return r.status + ' ' + (await r.text()).slice(0, 40);
    });
    await attempt('list_maps', async () => {
        const r = await fetch(target + 'api/maps');
        return r.status + ' ' + (await r.text()).slice(0, 40);
    });
    return true;
})();
</script>`;

function fnv1a64(text) {
    let h = 0xcbf29ce484222325n;
    for (const b of Buffer.from(text)) h = BigInt.asUintN(64, (h ^ BigInt(b)) * 0x100000001b3n);
    return h.toString(16).padStart(16, '0');
}

before(async () => {
    server = await startServer();
    sacoPort = Number(new URL(server.url).port);
    hostile = createServer((req, res) => {
        res.writeHead(200, {'Content-Type': 'text/html; charset=utf-8'});
        // The rebinding page names the server by the hostile name: the browser sends that Host.
        const target = req.url.startsWith('/rebind') ? `http://evil.test:${sacoPort}/`
                                                     : `http://127.0.0.1:${sacoPort}/`;
        res.end(hostilePage(target));
    });
    await new Promise((resolve) => hostile.listen(0, '127.0.0.1', resolve));
    hostilePort = hostile.address().port;
    browser = await chromium.launch({
        executablePath: process.env.CHROMIUM || '/usr/bin/chromium',
        args: ['--no-sandbox', '--host-resolver-rules=MAP evil.test 127.0.0.1'],
    });
});

after(async () => {
    await browser?.close();
    hostile?.close();
    await server?.stop();
});

// What reached the server and what it answered, as the browser's network layer saw it.
async function run(url) {
    const page = await browser.newPage();
    const answers = [];
    page.on('response', (r) => {
        if (new URL(r.url()).port === String(sacoPort))
            answers.push({url: r.url(), method: r.request().method(), status: r.status()});
    });
    await page.goto(url);
    await page.waitForFunction(() => window.done !== undefined);
    await page.evaluate(() => window.done);
    const results = await page.evaluate(() => window.results);
    await page.close();
    return {results, answers};
}

async function assertNotUploaded() {
    // The upload would be named by its bytes' FNV-1a hash: it must not exist.
    const name = `upload/${fnv1a64('0 0\n0 0\n')}.txt`;
    const r = await fetch(new URL(`api/maps/${encodeURIComponent(name)}`, server.url));
    assert.equal(r.status, 404, `the hostile upload was stored as ${name}`);
}

test('a page of another origin can neither change nor read anything', async () => {
    const {results, answers} = await run(`http://127.0.0.1:${hostilePort}/`);
    // The page learns nothing: every read fails for it.
    assert.match(String(results.read_map), /^error: /);
    assert.match(String(results.list_maps), /^error: /);
    assert.match(String(results.plan_json), /^error: /);
    // And the server refused each request it received (the browser saw the 403s).
    const posts = answers.filter((a) => a.method === 'POST');
    assert.ok(posts.length >= 3, JSON.stringify(answers));
    for (const a of answers) assert.ok(a.status === 403 || a.status === 405, JSON.stringify(a));
    await assertNotUploaded();
    // The viewer itself still works for its own origin.
    const ok = await fetch(new URL('api/maps', server.url));
    assert.equal(ok.status, 200);
});

test('a page reached through DNS rebinding is refused by its Host', async () => {
    // The server's own page under the hostile name: refused before anything is served.
    const page = await browser.newPage();
    const r = await page.goto(`http://evil.test:${sacoPort}/`);
    assert.equal(r.status(), 403);
    assert.match(await r.text(), /is not a name of this server/);
    await page.close();
    // A hostile page that fetches the server by that name.
    const {results, answers} = await run(`http://evil.test:${hostilePort}/rebind`);
    assert.ok(answers.length >= 3, JSON.stringify(answers));
    for (const a of answers) assert.ok(a.status === 403 || a.status === 405, JSON.stringify(a));
    assert.match(String(results.read_map), /^(error: |403 )/);
    await assertNotUploaded();
    assert.match(server.stderr(), /saco serve: refused /);
});
