// The viewer in a real browser against `$SACO serve --port 0`: clicks, runs, the metrics table,
// the URL state, the colony player, drawn pixels against the JSON path, errors in #error.
//   SACO=build/release/saco node --test tests/browser/
import assert from 'node:assert/strict';
import {readdirSync} from 'node:fs';
import {dirname, join} from 'node:path';
import {after, before, test} from 'node:test';
import {fileURLToPath} from 'node:url';

import {clickCell, decodePng, hexToRgb, launch, near, openViewer, startServer, state, table, waitIdle,} from './lib.mjs';

const LIMIT = {
    timeout: 60000
};
const MAP = 'paper/paper20_recon.txt';
let browser;

before(async () => {
    browser = await launch();
});
after(async () => {
    await browser?.close();
});

// Runs fn(server) with a fresh server, stopped at the end whatever happens.
async function withServer(fn) {
    const server = await startServer();
    try {
        await fn(server);
    } finally {
        await server.stop();
    }
}

async function pickMap(page, name) {
    await page.selectOption('#map-select', name);
    await page.waitForFunction(
        (n) => window.sacoViewer.state().map === n && !window.sacoViewer.state().busy, name);
}

async function pickPlanner(page, name) {
    await page.selectOption('#planner-select', name);
    await page.waitForFunction((n) => window.sacoViewer.state().planner === n, name);
}

async function press(page, id, runs) {
    await page.click(id);
    await waitIdle(page, runs);
}

const query = (page) => new URL(page.url()).searchParams;

// Distance from point p to the polyline pts (cells).
function distToPolyline(p, pts) {
    let best = Infinity;
    for (let i = 0; i < pts.length; i++) {
        const a = pts[i], b = pts[Math.min(i + 1, pts.length - 1)];
        const dx = b[0] - a[0], dy = b[1] - a[1];
        const L = dx * dx + dy * dy;
        const t = L ? Math.max(0, Math.min(1, ((p[0] - a[0]) * dx + (p[1] - a[1]) * dy) / L)) : 0;
        best = Math.min(best, Math.hypot(p[0] - a[0] - t * dx, p[1] - a[1] - t * dy));
    }
    return best;
}

test(
    'the page loads its ES modules from the server: each 200 as JavaScript, no errors', LIMIT,
    async () => {
        await withServer(async (server) => {
            // A colony run on load, so every module (the player and its chart too) has run.
            const page = await openViewer(browser, server, `/?map=${MAP}&planner=saco&seed=1`);
            await waitIdle(page, 1);
            const web = join(dirname(fileURLToPath(import.meta.url)), '..', '..', 'web', 'viewer');
            const modules = readdirSync(web).filter((f) => f.endsWith('.js')).sort();
            assert.ok(modules.includes('viewer.js') && modules.length > 1, modules.join(' '));
            const scripts =
                page.viewerResponses.filter((r) => r.request().resourceType() === 'script');
            assert.deepEqual(
                scripts.map((r) => new URL(r.url()).pathname.slice(1)).sort(), modules);
            for (const r of scripts) {
                assert.equal(r.status(), 200, r.url());
                assert.match(r.headers()['content-type'], /^text\/javascript\b/, r.url());
                assert.equal(r.headers()['x-content-type-options'], 'nosniff', r.url());
            }
            // One entry module from this origin and no inline script.
            assert.deepEqual(
                await page.$$eval('script', (all) => all.map((e) => [e.type, e.src, e.text])),
                [['module', new URL('/viewer.js', server.url).href, '']]);
            assert.equal((await table(page))[0].length, '28.63');
            assert.equal(await page.locator('#player').isVisible(), true);
            assert.deepEqual(page.viewerConsoleErrors, []);
            assert.deepEqual(page.viewerErrors, []);
            await page.close();
        });
    });

test(
    'clicks set start and goal, Run and Add overlay saco and astar, the table has their metrics',
    LIMIT, async () => {
        await withServer(async (server) => {
            const page = await openViewer(browser, server);
            await pickMap(page, MAP);
            let s = await state(page);
            assert.deepEqual([s.width, s.height], [20, 20]);
            // Clicks land on the cell cellToCanvas names; shift-click and the goal mode set the
            // goal.
            await clickCell(page, 3, 1);
            await clickCell(page, 17, 18, ['Shift']);
            s = await state(page);
            assert.deepEqual(s.start, [3, 1]);
            assert.deepEqual(s.goal, [17, 18]);
            await clickCell(page, 0, 0);
            await page.check('#mode-goal');
            await clickCell(page, 19, 19);
            s = await state(page);
            assert.deepEqual(s.start, [0, 0]);
            assert.deepEqual(s.goal, [19, 19]);
            assert.equal(query(page).get('start'), '0,0');
            assert.equal(query(page).get('goal'), '19,19');

            await pickPlanner(page, 'saco');
            await page.fill('#seed', '1');
            await page.dispatchEvent('#seed', 'change');
            await press(page, '#run', 1);
            await pickPlanner(page, 'astar');
            await press(page, '#add', 2);

            const rows = await table(page);
            assert.equal(rows.length, 2);
            assert.equal(rows[0].planner, 'saco');
            assert.equal(rows[0].seed, '1');
            assert.equal(rows[0].status, 'solved');
            assert.equal(rows[0].length, '28.63');  // as `saco plan paper20_recon.txt` prints
            assert.equal(rows[0].inflection_points, '5');
            assert.equal(rows[0].turning, '225.0');
            assert.equal(rows[0].min_clearance, '1.00');
            assert.equal(rows[1].planner, 'astar');
            assert.equal(rows[1].length, '28.63');
            assert.equal(rows[1].inflection_points, '7');
            // Every cell of the table is the run's JSON.
            s = await state(page);
            s.runs.forEach((run, i) => {
                const m = run.result.metrics;
                assert.equal(rows[i].length, m.length.toFixed(2));
                assert.equal(rows[i].inflection_points, String(m.inflection_points));
                assert.equal(rows[i].turning, m.turn_deg.toFixed(1));
                assert.equal(rows[i].min_clearance, m.min_clearance.toFixed(2));
                assert.equal(rows[i].time_ms, run.result.stats.runtime_ms.toFixed(2));
                assert.deepEqual(run.result.start, [0, 0]);
                assert.deepEqual(run.result.goal, [19, 19]);
            });
            assert.notEqual(s.runs[0].color, s.runs[1].color);
            assert.equal(query(page).get('planner'), 'astar');
            assert.equal(query(page).get('compare'), 'saco');

            // The URL reproduces both runs.
            const again = await openViewer(browser, server, '/?' + query(page).toString());
            const rows2 = await table(again);
            assert.deepEqual(
                rows2.map((r) => [r.planner, r.length]), [['saco', '28.63'], ['astar', '28.63']]);
            assert.deepEqual(page.viewerErrors.concat(again.viewerErrors), []);
            await page.close();
            await again.close();
        });
    });

test(
    'the URL alone plans: /?map=paper20_recon.txt&planner=saco&seed=1 shows length 28.63', LIMIT,
    async () => {
        await withServer(async (server) => {
            const page =
                await openViewer(browser, server, '/?map=paper20_recon.txt&planner=saco&seed=1');
            await waitIdle(page, 1);
            const rows = await table(page);
            assert.equal(rows.length, 1);
            assert.equal(rows[0].planner, 'saco');
            assert.equal(rows[0].length, '28.63');
            const s = await state(page);
            assert.ok(s.map.endsWith('paper20_recon.txt'), s.map);
            assert.deepEqual(s.start, [0, 0]);  // the CLI's default start and goal
            assert.deepEqual(s.goal, [19, 19]);
            assert.equal(s.runs[0].result.seed, 1);
            assert.equal(await page.isHidden('#error'), true);
            // The state went back into the URL.
            const q = query(page);
            assert.equal(q.get('start'), '0,0');
            assert.equal(q.get('goal'), '19,19');
            assert.equal(q.get('seed'), '1');
            // A parameter in the URL fills its form field and reaches the planner.
            const p2 = await openViewer(
                browser, server, '/?map=paper20_recon.txt&planner=saco&seed=1&param.ants=7');
            await waitIdle(p2, 1);
            assert.equal(await p2.inputValue('#param-ants'), '7');
            assert.equal((await state(p2)).runs[0].result.params.ants, 7);
            await page.close();
            await p2.close();
        });
    });

test('the colony player steps through iterations, drawing each best path and the curve', LIMIT, async () => {
    await withServer(async (server) => {
        const page = await openViewer(
            browser, server, '/?map=paper40_recon.txt&planner=aco&seed=3&param.backtrack=1');
        await waitIdle(page, 1);
        assert.equal(await page.isVisible('#player'), true);
        const s = await state(page);
        const its = s.runs[0].result.iterations;
        assert.ok(its.length >= 2, `frames: ${its.length}`);
        const label = () => page.getAttribute('#iter-label', 'data-iteration');
        assert.equal(await label(), String(its[its.length - 1].iteration));

        // To the first frame with the slider, then one step forward.
        await page.locator('#player-slider').fill('0');
        assert.equal(await label(), String(its[0].iteration));
        await page.click('#player-step');
        assert.equal(await label(), String(its[1].iteration));
        assert.match(
            await page.textContent('#iter-label'), new RegExp(`iteration ${its[1].iteration} /`));
        await page.click('#player-back');
        assert.equal(await label(), String(its[0].iteration));

        // The frame's best path is drawn in the run's colour (pheromone hidden to see it plainly).
        await page.uncheck('#show-heat');
        const frame = its.findIndex((f) => f.best_path.length > 2);
        assert.ok(frame >= 0, 'no frame has a best path');
        await page.locator('#player-slider').fill(String(frame));
        const colour = hexToRgb(s.runs[0].color);
        const samples = await page.evaluate(
            (pts) => pts.map(
                ([x, y]) => window.sacoViewer.pixel(...window.sacoViewer.cellToCanvas(x, y))),
            its[frame].best_path.slice(1, -1));
        for (const [i, px] of samples.entries()) {
            assert.ok(
                near(px, colour),
                `best path cell ${its[frame].best_path[i + 1]}: ${px} vs ${colour}`);
        }
        // Frame 0's best path is longer than the final one: cells of the final path far from it are
        // not drawn in the run's colour while the player shows frame 0.
        await page.locator('#player-slider').fill('0');
        const last = its[its.length - 1].best_path;
        const away = last.filter((c) => distToPolyline(c, its[0].best_path) >= 2);
        assert.ok(away.length > 0, 'the best path never changed');
        const awayPx = await page.evaluate(
            (pts) => pts.map(
                ([x, y]) => window.sacoViewer.pixel(...window.sacoViewer.cellToCanvas(x, y))),
            away);
        for (const [i, px] of awayPx.entries())
            assert.ok(!near(px, colour, 40), `cell ${away[i]} at frame 0: ${px}`);
        await page.locator('#player-slider').fill(String(frame));

        // The pheromone overlay tints free cells when shown.
        const free = await page.evaluate(async () => {
            const st = window.sacoViewer.state();
            const cells = (await (await fetch('/api/maps/' + st.map)).json()).cells;
            const r = st.runs[0].result;
            const ph = r.iterations[st.player.frame].pheromone;
            const shown = r.path.concat(r.iterations[st.player.frame].best_path);
            let best = -1, cell = null;
            for (let y = 0; y < st.height; y++) {
                for (let x = 0; x < st.width; x++) {
                    const v =
                        ph.values[Math.floor(y * ph.height / st.height) * ph.width + Math.floor(x * ph.width / st.width)];
                    if (v > best && cells[y * st.width + x] === '0' &&
                        !shown.some((p) => Math.abs(p[0] - x) + Math.abs(p[1] - y) < 2)) {
                        best = v;
                        cell = [x, y];
                    }
                }
            }
            return cell;
        });
        const plain = await page.evaluate(
            (c) => window.sacoViewer.pixel(...window.sacoViewer.cellToCanvas(...c)), free);
        await page.check('#show-heat');
        const tinted = await page.evaluate(
            (c) => window.sacoViewer.pixel(...window.sacoViewer.cellToCanvas(...c)), free);
        assert.notDeepEqual(plain.slice(0, 3), tinted.slice(0, 3), `cell ${free}`);

        // Convergence curve: one point per frame with a best length; the marker at the frame.
        const points = await page.getAttribute('#convergence polyline.best-so-far', 'points');
        assert.equal(
            points.trim().split(/\s+/).length, its.filter((f) => f.best_length !== null).length);
        assert.equal(
            await page.getAttribute('#convergence line.current', 'data-iteration'),
            String(its[frame].iteration));

        // Play runs to the last frame by itself.
        await page.locator('#player-slider').fill('0');
        await page.click('#player-play');
        await page.waitForFunction(
            (n) => window.sacoViewer.state().player.frame === n, its.length - 1, {timeout: 30000});
        await page.close();
    });
});

test('saco-paper: the curve is the shortest length so far and the overlay states its range', LIMIT,
     async () => {
         await withServer(async (server) => {
             const page = await openViewer(
                 browser, server, '/?map=classic20.txt&planner=saco-paper&seed=4');
             await waitIdle(page, 1);
             const s = await state(page);
             const r = s.runs[0].result;
             const its = r.iterations;
             assert.ok(its.length >= 2, `frames: ${its.length}`);
             // This run's best by fitness gets longer at some frame (what the curve must not show).
             const own = its.map((f) => f.best_length).filter((v) => typeof v === 'number');
             assert.ok(own.some((v, i) => i > 0 && v > own[i - 1]), `frames' lengths ${own}`);
             // Never rising: SVG y grows downwards, so each point's y is at least the one before.
             const points = await page.getAttribute('#convergence polyline.best-so-far', 'points');
             const ys = points.trim().split(/\s+/).map((p) => Number(p.split(',')[1]));
             assert.ok(ys.length >= 2, points);
             for (let i = 1; i < ys.length; i++)
                 assert.ok(ys[i] >= ys[i - 1] - 1e-6, `point ${i}: ${ys[i]} above ${ys[i - 1]}`);
             // The legend states the shown frame's range over the cells with pheromone, and the
             // overlay uses it: the strongest and the faintest of those cells differ in colour.
             const ph = its[s.player.frame].pheromone;
             const positive = ph.values.filter((v) => v > 0);
             const lo = Math.min(...positive), hi = Math.max(...positive);
             const legend = await page.textContent('#heat-range');
             assert.match(legend, /^pheromone \d+\.\d+ \(faint\) to \d+\.\d+ \(strong\)$/);
             const [a, b] = legend.match(/\d+\.\d+/g).map(Number);
             const digits = legend.match(/\d+\.(\d+)/)[1].length;
             assert.ok(Math.abs(a - lo) <= 0.6 * 10 ** -digits, `${legend} vs ${lo}`);
             assert.ok(Math.abs(b - hi) <= 0.6 * 10 ** -digits, `${legend} vs ${hi}`);
             assert.ok(hi < 1.2 * lo, `saco-paper's field spans ${lo}..${hi}: not the narrow case`);
             // The faintest and the strongest free cells away from the drawn paths.
             const ends = await page.evaluate(async () => {
                 const st = window.sacoViewer.state();
                 const cells = (await (await fetch('/api/maps/' + st.map)).json()).cells;
                 const r = st.runs[0].result;
                 const ph = r.iterations[st.player.frame].pheromone;
                 const shown = r.path.concat(r.iterations[st.player.frame].best_path);
                 let low = null, high = null;
                 for (let y = 0; y < st.height; y++) {
                     for (let x = 0; x < st.width; x++) {
                         const v = ph.values[Math.floor(y * ph.height / st.height) * ph.width +
                                             Math.floor(x * ph.width / st.width)];
                         if (!(v > 0) || cells[y * st.width + x] !== '0' ||
                             shown.some((p) => Math.abs(p[0] - x) + Math.abs(p[1] - y) < 2))
                             continue;
                         if (!low || v < low.v) low = {v, x, y};
                         if (!high || v > high.v) high = {v, x, y};
                     }
                 }
                 const px = (c) =>
                     window.sacoViewer.pixel(...window.sacoViewer.cellToCanvas(c.x, c.y));
                 return low && {low: low.v, high: high.v, faint: px(low), strong: px(high)};
             });
             assert.ok(ends, 'no free cell with pheromone away from the paths');
             const t = (v) => (v - lo) / (hi - lo);
             assert.ok(t(ends.high) - t(ends.low) >= 0.3,
                       `cells ${ends.low}..${ends.high} of ${lo}..${hi}`);
             // Scaled from 0 these two would differ by a few alpha levels; over the range, by many.
             const diff =
                 ends.faint.slice(0, 3).reduce((d, v, i) => d + Math.abs(v - ends.strong[i]), 0);
             assert.ok(diff > 40, `faint ${ends.faint} and strong ${ends.strong} look alike`);
             await page.uncheck('#show-heat');
             assert.equal(await page.textContent('#heat-range'), 'pheromone');
             await page.close();
         });
     });

test(
    'drawn pixels: the screenshot shows the path colour on every JSON path cell, not far from it',
    LIMIT, async () => {
        await withServer(async (server) => {
            const page = await openViewer(
                browser, server, '/?map=paper40_recon.txt&planner=saco&seed=1&smooth=none');
            await waitIdle(page, 1);
            await page.uncheck('#show-heat');
            const s = await state(page);
            const res = s.runs[0].result;
            assert.equal(res.status, 'solved');
            const shot = decodePng(await page.locator('#map-canvas').screenshot());
            const pos = await page.evaluate(
                (pts) => pts.map(([x, y]) => window.sacoViewer.cellToCanvas(x, y)), res.path);
            const colour = hexToRgb(s.runs[0].color);
            // Endpoints carry the start/goal markers.
            for (let i = 1; i < res.path.length - 1; i++) {
                assert.ok(
                    near(shot.at(...pos[i]), colour),
                    `path cell ${res.path[i]}: ${shot.at(...pos[i])} vs ${colour}`);
            }
            // Free cells at least 3 cells from the path: the free colour, not the path's.
            const cells = [];
            for (let y = 0; y < s.height; y++) {
                for (let x = 0; x < s.width; x++) {
                    if (distToPolyline([x, y], res.path) >= 3) cells.push([x, y]);
                }
            }
            const far = await page.evaluate(
                (cs) => cs.map(([x, y]) => window.sacoViewer.cellToCanvas(x, y)), cells);
            const map = await page.evaluate(
                async (name) => (await (await fetch('/api/maps/' + name)).json()).cells, s.map);
            let free = 0;
            cells.forEach(([x, y], i) => {
                const px = shot.at(...far[i]);
                assert.ok(
                    !near(px, colour, 40), `cell ${x},${y} far from the path has the path colour`);
                if (map[y * s.width + x] === '0') {
                    free++;
                    assert.ok(near(px, [255, 255, 255], 4), `free cell ${x},${y}: ${px}`);
                } else if (map[y * s.width + x] === '1') {
                    assert.ok(near(px, [47, 54, 64], 4), `obstacle cell ${x},${y}: ${px}`);
                }
            });
            assert.ok(free > 50, `only ${free} free cells sampled`);
            await page.close();
        });
    });

test(
    'pan and zoom keep clicks on the right cell; inflation cells have their colour', LIMIT,
    async () => {
        await withServer(async (server) => {
            const page = await openViewer(browser, server);
            await pickMap(page, MAP);
            const before = (await state(page)).view;
            const [cx, cy] = await page.evaluate(() => window.sacoViewer.cellToClient(10, 10));
            await page.mouse.move(cx, cy);
            await page.mouse.wheel(0, -400);
            await page.waitForFunction(
                (s0) => window.sacoViewer.state().view.scale > s0, before.scale);
            await page.click('#zoom-in');
            // Drag pans without setting the start.
            const start0 = (await state(page)).start;
            await page.mouse.move(cx, cy);
            await page.mouse.down();
            await page.mouse.move(cx - 60, cy - 40, {steps: 5});
            await page.mouse.up();
            const v = (await state(page)).view;
            assert.ok(v.scale > before.scale * 1.3, `${v.scale} vs ${before.scale}`);
            assert.deepEqual((await state(page)).start, start0);
            const cell = await page.evaluate(() => {
                const {canvasToCell, cellToCanvas} = window.sacoViewer;
                return canvasToCell(...cellToCanvas(12, 9));
            });
            assert.deepEqual(cell, [12, 9]);
            await clickCell(page, 12, 9);
            assert.deepEqual((await state(page)).start, [12, 9]);
            await page.click('#zoom-fit');

            // Inflate by 1: the margin cells (2 in the map document) drawn in the margin colour.
            await page.fill('#inflate', '1');
            await page.dispatchEvent('#inflate', 'change');
            await page.waitForFunction(
                () => !window.sacoViewer.state().busy && window.sacoViewer.state().inflate === '1');
            const px = await page.evaluate(async () => {
                const st = window.sacoViewer.state();
                const doc = await (await fetch('/api/maps/' + st.map + '?inflate=1')).json();
                const i = doc.cells.indexOf('2');
                return i < 0 ? null :
                               window.sacoViewer.pixel(...window.sacoViewer.cellToCanvas(
                                   i % doc.width, Math.floor(i / doc.width)));
            });
            assert.ok(px, 'no inflation cell');
            assert.ok(near(px, [169, 204, 227], 4), `inflation cell: ${px}`);
            assert.equal(query(page).get('inflate'), '1');
            await page.close();
        });
    });

test('API errors go to #error: a bad parameter, an unknown map', LIMIT, async () => {
    await withServer(async (server) => {
        const page = await openViewer(browser, server);
        await pickMap(page, MAP);
        await pickPlanner(page, 'saco');
        assert.equal(await page.isHidden('#error'), true);
        await page.fill('#param-alpha', '99');
        await page.dispatchEvent('#param-alpha', 'change');
        assert.equal(query(page).get('param.alpha'), '99');
        await page.click('#run');
        await waitIdle(page, 0);
        assert.equal(await page.isVisible('#error'), true);
        const text = await page.textContent('#error');
        assert.match(text, /alpha/);
        assert.match(text, /out of range/);
        assert.equal(await page.getAttribute('#error', 'data-status'), '400');
        // Fixed: the next run clears the message.
        await page.fill('#param-alpha', '2');
        await page.dispatchEvent('#param-alpha', 'change');
        await press(page, '#run', 1);
        assert.equal(await page.isHidden('#error'), true);

        const p2 = await openViewer(browser, server, '/?map=no_such_map.txt&planner=astar');
        assert.equal(await p2.isVisible('#error'), true);
        assert.equal(await p2.getAttribute('#error', 'data-status'), '404');
        assert.deepEqual(
            page.viewerErrors.concat(p2.viewerErrors), []);  // no alert(), no exception
        await page.close();
        await p2.close();
    });
});

test('a plan with costs: the cost inputs are sent, the notes list its warnings and cost layer',
     LIMIT, async () => {
         await withServer(async (server) => {
             const page = await openViewer(browser, server);
             await pickMap(page, MAP);
             await pickPlanner(page, 'astar');
             // A margin of half a cell puts goal (2,4) inside it: the plan escapes it.
             await page.fill('#inflate', '0.5');
             await page.dispatchEvent('#inflate', 'change');
             await waitIdle(page, 0);
             await clickCell(page, 2, 4, ['Shift']);
             await page.click('#costs-box summary');
             await page.fill('#inflation-radius', '2');
             await page.dispatchEvent('#inflation-radius', 'change');
             await page.fill('#cost-travel-multiplier', '1');
             await page.dispatchEvent('#cost-travel-multiplier', 'change');
             assert.equal(query(page).get('inflation_radius'), '2');
             assert.equal(query(page).get('cost_travel_multiplier'), '1');
             await press(page, '#run', 1);
             const s = await state(page);
             const res = s.runs[0].result;
             assert.equal(s.runs[0].request.inflation_radius, 2);
             assert.equal(s.runs[0].request.cost_travel_multiplier, 1);
             assert.equal(res.costs.source, 'inflation');
             assert.ok(res.warnings.length > 0, JSON.stringify(res.warnings));
             const rows = await table(page);
             assert.equal(rows[0].path_cost, res.metrics.path_cost.toFixed(2));
             assert.equal(rows[0].mean_clearance, res.metrics.mean_clearance.toFixed(2));
             assert.deepEqual(s.notes, [
                 ...res.warnings.map((w) => `astar: warning: ${w}`),
                 'astar: costs from Nav2 inflation layer (inflation radius 2, cost scaling ' +
                     'factor 10, inscribed radius 0 map units), cost travel multiplier 1',
             ]);
             // A binary plan has no notes. (The margin first: leaving its field for the Run
             // button would reload the map and disable the button under the click.)
             await page.fill('#inflate', '');
             await page.dispatchEvent('#inflate', 'change');
             await waitIdle(page, 1);
             await page.fill('#inflation-radius', '');
             await page.dispatchEvent('#inflation-radius', 'change');
             await page.fill('#cost-travel-multiplier', '');
             await page.dispatchEvent('#cost-travel-multiplier', 'change');
             // The run that replaces the first one (a new id), not the first one still shown.
             const first = (await state(page)).runs[0].id;
             await page.click('#run');
             await page.waitForFunction((id) => {
                 const v = window.sacoViewer.state();
                 return !v.busy && (v.runs.length !== 1 || v.runs[0].id !== id ||
                                    !document.getElementById('error').hidden);
             }, first, {timeout: 30000});
             assert.equal(await page.isHidden('#error'), true, await page.textContent('#error'));
             assert.deepEqual((await state(page)).notes, []);
             assert.equal(query(page).get('inflation_radius'), null);
             assert.deepEqual(page.viewerErrors, []);
             await page.close();
         });
     });
