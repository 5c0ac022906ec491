// A stand-in for `saco serve` while developing the page (not used by the tests): serves
// web/viewer/ and the /api endpoints of docs/viewer.md by running the saco CLI per request.
// Matrix and MovingAI maps only, no inflation; the colony trace's pheromone field is invented.
//   node tests/browser/mock_server.mjs [--port N] [--saco PATH] [--web DIR]
import {execFile} from 'node:child_process';
import {readdirSync, readFileSync, statSync} from 'node:fs';
import {createServer} from 'node:http';
import {dirname, join, relative} from 'node:path';
import {fileURLToPath} from 'node:url';

const root = join(dirname(fileURLToPath(import.meta.url)), '..', '..');
const arg = (name, def) => {
    const i = process.argv.indexOf(name);
    return i > 0 ? process.argv[i + 1] : def;
};
const saco = arg('--saco', join(root, 'build', 'release', 'saco'));
const mapsDir = join(root, 'data', 'maps');
const webDir = arg('--web', join(root, 'web', 'viewer'));

function walk(dir) {
    return readdirSync(dir).flatMap((n) => {
        const p = join(dir, n);
        return statSync(p).isDirectory() ? walk(p) : [p];
    });
}
const maps =
    walk(mapsDir)
        .filter((p) => /\.(txt|map)$/.test(p) && !p.endsWith('SOURCES.md'))
        .map(
            (p) =>
                ({name: relative(mapsDir, p), format: p.endsWith('.map') ? 'movingai' : 'matrix'}))
        .sort((a, b) => (a.name < b.name ? -1 : 1));

function resolve(name) {
    return maps.find((m) => m.name === name) || maps.find((m) => m.name.split('/').pop() === name);
}

function readMap(m) {
    const text = readFileSync(join(mapsDir, m.name), 'utf8').split('\n');
    let rows;
    if (m.format === 'movingai') {
        const at = text.indexOf('map');
        rows = text.slice(at + 1)
                   .filter((l) => l.length)
                   .map((l) => [...l.trim()].map((c) => ('.GS'.includes(c) ? '0' : '1')).join(''));
    } else {
        rows = text.filter((l) => l.trim() && !l.startsWith('#'))
                   .map((l) => l.trim().split(/\s+/).join(''));
    }
    const height = rows.length, width = rows[0].length;
    return {
        name: m.name,
        format: m.format,
        width,
        height,
        inflate: 0,
        frame: {resolution: 1, origin: [0, 0, 0], name: 'map'},
        default_start: [0, 0],
        default_goal: [width - 1, height - 1],
        cells: rows.join(''),
    };
}

function send(res, code, body, type = 'application/json') {
    res.writeHead(
        code,
        {'Content-Type': type, 'Cache-Control': 'no-store', 'X-Content-Type-Options': 'nosniff'});
    res.end(typeof body === 'string' ? body : JSON.stringify(body));
}

function run(args, cb) {
    execFile(saco, args, {maxBuffer: 1 << 28}, (err, stdout, stderr) => {
        const code = err ? err.code : 0;
        cb(code, stdout, stderr.trim().replace(/^error: /, ''));
    });
}

function plan(req, res, body) {
    let o;
    try {
        o = JSON.parse(body);
    } catch (e) {
        return send(res, 400, {error: 'malformed JSON: ' + e.message});
    }
    const m = resolve(o.map || '');
    if (!m) return send(res, 404, {error: `unknown map '${o.map}'`});
    const args = ['plan', join(mapsDir, m.name), '--json', '-'];
    if (o.planner) args.push('--planner', o.planner);
    if (o.start) args.push('--start', o.start.join(','));
    if (o.goal) args.push('--goal', o.goal.join(','));
    if (o.seed !== undefined) args.push('--seed', String(o.seed));
    if (o.smooth) args.push('--smooth', o.smooth);
    if (o.inflate) args.push('--inflate', String(o.inflate));
    for (const [k, v] of Object.entries(o.params || {})) args.push('--param', `${k}=${v}`);
    run(args, (code, out, err) => {
        if (code !== 0 && code !== 2) return send(res, 400, {error: err});
        const doc = JSON.parse(out);
        if (o.trace && Array.isArray(doc.trace) && doc.trace.length) {
            const every = o.trace.every || 1, w = Math.min(64, doc.map.width),
                  h = Math.min(64, doc.map.height);
            doc.iterations =
                doc.trace.filter((t, i) => (i + 1) % every === 0 || i === doc.trace.length - 1)
                    .map((t, k) => ({
                             iteration: t.iteration,
                             best_path: doc.path.slice(
                                 0,
                                 Math.max(
                                     2,
                                     Math.round(
                                         doc.path.length *
                                         Math.min(1, (k + 1) * every / doc.trace.length)))),
                             best_length: t.best_length,
                             pheromone: {
                                 width: w,
                                 height: h,
                                 max: 1,
                                 values: Array.from(
                                     {length: w * h}, (_, j) => ((j * 7 + k * 13) % 17) / 16)
                             },
                         }));
        }
        send(res, 200, doc);
    });
}

// The page, its style and its ES modules: every file of web/viewer/ at /NAME, as saco serve has
// them.
const statics = {
    '/': 'index.html'
};
for (const f of readdirSync(webDir)) statics['/' + f] = f;
const types = {
    html: 'text/html',
    js: 'text/javascript',
    css: 'text/css'
};
const server = createServer((req, res) => {
    const url = new URL(req.url, 'http://x');
    let body = '';
    req.on('data', (c) => (body += c));
    req.on('end', () => {
        if (req.method === 'GET' && statics[url.pathname]) {
            const f = statics[url.pathname];
            return send(res, 200, readFileSync(join(webDir, f), 'utf8'), types[f.split('.').pop()]);
        }
        if (url.pathname === '/api/planners') {
            return run(['planners', '--json'], (code, out) => send(res, 200, out));
        }
        if (url.pathname === '/api/maps') return send(res, 200, {maps});
        if (url.pathname.startsWith('/api/maps/')) {
            const m = resolve(decodeURIComponent(url.pathname.slice('/api/maps/'.length)));
            return m ? send(res, 200, readMap(m)) : send(res, 404, {error: 'unknown map'});
        }
        if (url.pathname === '/api/plan' && req.method === 'POST') return plan(req, res, body);
        send(res, 404, {error: 'no such path'});
    });
});
server.listen(Number(arg('--port', 0)), '127.0.0.1', () => {
    console.log(`saco serve: listening on http://127.0.0.1:${server.address().port}/`);
});
