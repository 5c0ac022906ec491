// Helpers of the browser tests: start `$SACO serve --port 0`, drive Debian's chromium with
// playwright-core, decode screenshots (PNG) without further dependencies.
import {spawn} from 'node:child_process';
import {once} from 'node:events';
import {dirname, join} from 'node:path';
import {fileURLToPath} from 'node:url';
import {inflateSync} from 'node:zlib';
import {chromium} from 'playwright-core';

const here = dirname(fileURLToPath(import.meta.url));

// Starts the server and resolves to {url, stop()} once it printed its listening line.
// SACO_MOCK=1 runs tests/browser/mock_server.mjs instead (page development only).
export async function startServer(extraArgs = []) {
    const saco = process.env.SACO;
    let cmd, args;
    if (process.env.SACO_MOCK) {
        cmd = process.execPath;
        args = [join(here, 'mock_server.mjs'), '--port', '0', ...(saco ? ['--saco', saco] : [])];
        if (process.env.SACO_MOCK_WEB) args.push('--web', process.env.SACO_MOCK_WEB);
    } else {
        if (!saco) throw new Error('set SACO to the saco executable (SACO=build/release/saco)');
        cmd = saco;
        args = ['serve', '--port', '0', ...extraArgs];
    }
    const child = spawn(cmd, args, {stdio: ['ignore', 'pipe', 'pipe']});
    let out = '', err = '';
    child.stderr.on('data', (d) => (err += d));
    const url = await new Promise((resolve, reject) => {
        const timer = setTimeout(
            () => reject(new Error(`no listening line within 20 s; stderr: ${err}`)), 20000);
        child.stdout.on('data', (d) => {
            out += d;
            const m = /saco serve: listening on (http:\/\/\S+\/)/.exec(out);
            if (m) {
                clearTimeout(timer);
                resolve(m[1]);
            }
        });
        child.on('exit', (code) => {
            clearTimeout(timer);
            reject(new Error(`${cmd} exited with ${code} before listening; stderr: ${err}`));
        });
    });
    return {
        url,
        stderr: () => err,
        async stop() {
            if (child.exitCode !== null || child.signalCode !== null) return;
            const exited = once(child, 'exit');
            child.kill('SIGTERM');
            const t = setTimeout(() => child.kill('SIGKILL'), 5000);
            await exited;
            clearTimeout(t);
        },
    };
}

export async function launch() {
    return chromium.launch({
        executablePath: process.env.CHROMIUM || '/usr/bin/chromium',
        args: ['--no-sandbox'],
    });
}

// A page of the viewer at server.url + query, after its initial load (and plan) finished.
export async function openViewer(browser, server, query = '') {
    const page = await browser.newPage({viewport: {width: 1280, height: 900}});
    const errors = [];
    page.on('pageerror', (e) => errors.push(e.message));
    page.on('dialog', (d) => {
        errors.push('dialog: ' + d.message());
        d.dismiss();
    });
    page.viewerErrors = errors;
    // What the page fetched and what the console reported as errors (a failed request is one).
    page.viewerResponses = [];
    page.viewerConsoleErrors = [];
    page.on('response', (r) => page.viewerResponses.push(r));
    page.on('console', (m) => {
        // The browser's own request of /favicon.ico (the page names no icon) is not the page's.
        const at = m.location().url || '';
        if (m.type() === 'error' && !at.endsWith('/favicon.ico'))
            page.viewerConsoleErrors.push(m.text() + (at ? ' (' + at + ')' : ''));
    });
    await page.goto(new URL(query, server.url).href);
    try {
        await waitIdle(page);
    } catch (e) {
        // A page that never gets ready (a module not loaded, say) names why.
        e.message += `; console errors: ${JSON.stringify(page.viewerConsoleErrors)}` +
            `; page errors: ${JSON.stringify(errors)}`;
        throw e;
    }
    return page;
}

export async function waitIdle(page, runs) {
    await page.waitForFunction(
        (n) => window.sacoViewer && window.sacoViewer.ready && !window.sacoViewer.state().busy &&
            (n === undefined || window.sacoViewer.state().runs.length === n),
        runs, {timeout: 30000});
}

export const state = (page) => page.evaluate(() => window.sacoViewer.state());

export async function clickCell(page, x, y, modifiers = []) {
    const [cx, cy] = await page.evaluate(([a, b]) => window.sacoViewer.cellToClient(a, b), [x, y]);
    // mouse.click takes no modifiers: hold them on the keyboard.
    for (const m of modifiers) await page.keyboard.down(m);
    await page.mouse.click(cx, cy);
    for (const m of modifiers) await page.keyboard.up(m);
}

// Metrics table as [{planner, seed, status, length, ...}] (the td's data-col names).
export async function table(page) {
    return page.$$eval('#runs-body tr', (rows) => rows.map((tr) => {
        const o = {};
        for (const td of tr.querySelectorAll('td[data-col]')) o[td.dataset.col] = td.textContent;
        return o;
    }));
}

export function hexToRgb(hex) {
    const n = parseInt(hex.slice(1), 16);
    return [(n >> 16) & 255, (n >> 8) & 255, n & 255];
}

export function near(a, b, tol = 12) {
    return Math.abs(a[0] - b[0]) <= tol && Math.abs(a[1] - b[1]) <= tol &&
        Math.abs(a[2] - b[2]) <= tol;
}

// Minimal PNG decoder (8-bit RGB/RGBA, not interlaced: what chromium's screenshots are).
export function decodePng(buf) {
    if (buf.readUInt32BE(0) !== 0x89504e47) throw new Error('not a PNG');
    let pos = 8, width = 0, height = 0, bitDepth = 0, colorType = 0;
    const idat = [];
    while (pos < buf.length) {
        const len = buf.readUInt32BE(pos);
        const type = buf.toString('latin1', pos + 4, pos + 8);
        const data = buf.subarray(pos + 8, pos + 8 + len);
        if (type === 'IHDR') {
            width = data.readUInt32BE(0);
            height = data.readUInt32BE(4);
            bitDepth = data[8];
            colorType = data[9];
            if (data[12] !== 0) throw new Error('interlaced PNG');
        } else if (type === 'IDAT') {
            idat.push(data);
        } else if (type === 'IEND') {
            break;
        }
        pos += 12 + len;
    }
    if (bitDepth !== 8 || (colorType !== 2 && colorType !== 6)) {
        throw new Error(`PNG bit depth ${bitDepth} colour type ${colorType} not handled`);
    }
    const bpp = colorType === 6 ? 4 : 3;
    const raw = inflateSync(Buffer.concat(idat));
    const stride = width * bpp;
    const px = Buffer.alloc(height * stride);
    for (let y = 0; y < height; y++) {
        const f = raw[y * (stride + 1)];
        const line = raw.subarray(y * (stride + 1) + 1, (y + 1) * (stride + 1));
        for (let i = 0; i < stride; i++) {
            const a = i >= bpp ? px[y * stride + i - bpp] : 0;
            const b = y > 0 ? px[(y - 1) * stride + i] : 0;
            const c = y > 0 && i >= bpp ? px[(y - 1) * stride + i - bpp] : 0;
            let v = line[i];
            if (f === 1)
                v += a;
            else if (f === 2)
                v += b;
            else if (f === 3)
                v += (a + b) >> 1;
            else if (f === 4) {
                const p = a + b - c, pa = Math.abs(p - a), pb = Math.abs(p - b),
                      pc = Math.abs(p - c);
                v += pa <= pb && pa <= pc ? a : pb <= pc ? b : c;
            }
            px[y * stride + i] = v & 255;
        }
    }
    return {
        width,
        height,
        at(x, y) {
            const o = Math.floor(y) * stride + Math.floor(x) * bpp;
            return [px[o], px[o + 1], px[o + 2]];
        },
    };
}
