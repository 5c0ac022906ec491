// The shown runs: their colours and the metrics table (one row per run, `x` removes it, a click
// on a colony run's row shows it in the player).
import {esc, fmt} from './format.js';
import {draw} from './map-canvas.js';
import {setPlayer} from './player.js';
import {$, RUN_COLORS, S} from './state.js';
import {updateUrl} from './url.js';

export function renderRuns() {
    const body = $('runs-body');
    body.textContent = '';
    for (const run of S.runs) {
        const res = run.result;
        const m = res.metrics || {};
        const sm = res.smoothed_metrics || {};
        const st = res.stats || {};
        const tr = document.createElement('tr');
        tr.dataset.run = String(run.id);
        tr.dataset.planner = run.planner;
        if (run === S.player.run) tr.classList.add('selected');
        const cells = [
            ['swatch', `<span class="swatch" style="background:${run.color}"></span>`, run.color],
            ['planner', esc(res.planner), res.planner],
            ['seed', esc(String(res.seed)), res.seed],
            ['status', esc(res.status), res.status],
            ['length', fmt(m.length, 2), m.length],
            ['inflection_points', m.inflection_points ?? '-', m.inflection_points],
            ['turning', fmt(m.turn_deg, 1), m.turn_deg],
            ['min_clearance', fmt(m.min_clearance, 2), m.min_clearance],
            ['mean_clearance', fmt(m.mean_clearance, 2), m.mean_clearance],
            ['path_cost', fmt(m.path_cost, 2), m.path_cost],
            ['time_ms', fmt(st.runtime_ms, 2), st.runtime_ms],
            ['smoothed_length', fmt(sm.length, 2), sm.length],
        ];
        for (const [col, html, raw] of cells) {
            const td = document.createElement('td');
            td.dataset.col = col;
            if (raw !== undefined && raw !== null) td.dataset.value = String(raw);
            td.innerHTML = String(html);
            tr.appendChild(td);
        }
        const td = document.createElement('td');
        const rm = document.createElement('button');
        rm.type = 'button';
        rm.className = 'remove';
        rm.title = 'remove this run';
        rm.textContent = '\u00d7';
        rm.addEventListener('click', (e) => {
            e.stopPropagation();
            S.runs = S.runs.filter((x) => x !== run);
            if (S.player.run === run) setPlayer(lastColonyRun());
            renderRuns();
            draw();
            updateUrl();
        });
        td.appendChild(rm);
        tr.appendChild(td);
        if (res.iterations && res.iterations.length) {
            tr.title = 'click: show this run in the colony player';
            tr.addEventListener('click', () => {
                setPlayer(run);
                renderRuns();
                draw();
            });
        }
        body.appendChild(tr);
    }
    renderNotes();
}

// "0.7 map units" style numbers for the notes.
const num = (v) => (typeof v === 'number' ? String(Number(v.toPrecision(6))) : '-');

// What the latest run tells beside its metrics: its warnings (a start or goal that left the
// inflation margin) and the cost layer it planned on. The layer itself is not drawn: the plan
// document carries its settings, not its cells.
function renderNotes() {
    const list = $('run-notes');
    list.textContent = '';
    const run = S.runs[S.runs.length - 1];
    if (!run) return;
    const res = run.result;
    const add = (cls, text) => {
        const li = document.createElement('li');
        li.className = cls;
        li.textContent = text;  // text, never HTML: messages quote file names
        list.appendChild(li);
    };
    for (const w of res.warnings || []) add('warning', `${res.planner}: warning: ${w}`);
    const c = res.costs;
    if (c) {
        const from = c.source === 'inflation' ?
            `Nav2 inflation layer (inflation radius ${num(c.inflation_radius)}, ` +
                `cost scaling factor ${num(c.cost_scaling_factor)}, inscribed radius ` +
                `${num(c.inscribed_radius)} map units)` :
            c.source === 'costmap' ? `costmap ${c.costmap}` : c.source;
        add('costs', `${res.planner}: costs from ${from}, cost travel multiplier ` +
                `${num(c.cost_travel_multiplier)}`);
    }
}

function lastColonyRun() {
    for (let i = S.runs.length - 1; i >= 0; i--) {
        const it = S.runs[i].result.iterations;
        if (it && it.length) return S.runs[i];
    }
    return null;
}

export function nextColor() {
    const used = new Set(S.runs.map((r) => r.color));
    return RUN_COLORS.find((c) => !used.has(c)) || RUN_COLORS[S.runs.length % RUN_COLORS.length];
}
