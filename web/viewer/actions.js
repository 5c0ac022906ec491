// What the page asks of the server: load a map (GET /api/maps/NAME) and plan on it
// (POST /api/plan), each updating S, the page and the URL whatever the answer.
import {api, mapPath} from './api.js';
import {buildMapImages, draw, fitView} from './map-canvas.js';
import {paramJson} from './params.js';
import {setPlayer} from './player.js';
import {nextColor, renderRuns} from './runs.js';
import {$, isColony, MAX_FRAMES, plannerInfo, S} from './state.js';
import {renderEndpoints, setBusy, showError} from './status.js';
import {updateUrl} from './url.js';

let runCounter = 0;

// Loads map `name` with the form's inflation; keepEndpoints keeps start and goal when inside it.
export async function loadMap(name, keepEndpoints) {
    const q = new URLSearchParams();
    if (S.inflate !== '') q.set('inflate', S.inflate);
    if (S.inflationRule !== 'overlap') q.set('inflation_rule', S.inflationRule);
    const qs = q.toString();
    setBusy(1);
    try {
        const doc = await api(mapPath(name) + (qs ? '?' + qs : ''));
        const changed = doc.name !== S.mapName;
        S.map = doc;
        S.mapName = doc.name;
        buildMapImages();
        const inside = (c) => c && c[0] >= 0 && c[1] >= 0 && c[0] < doc.width && c[1] < doc.height;
        if (!keepEndpoints || !inside(S.start)) S.start = doc.default_start.slice();
        if (!keepEndpoints || !inside(S.goal)) S.goal = doc.default_goal.slice();
        if (changed) {
            S.runs = [];
            setPlayer(null);
            renderRuns();
            fitView();
        }
        selectMapOption();
        $('map-info').textContent = `${doc.width} x ${doc.height} cells, ${doc.format}` +
            (doc.inflate ? `, inflated by ${doc.inflate}` : '');
        showError('');
        return true;
    } catch (e) {
        showError(e.message, e.status);
        return false;
    } finally {
        setBusy(-1);
        renderEndpoints();
        draw();
        updateUrl();
    }
}

function selectMapOption() {
    const sel = $('map-select');
    if (![...sel.options].some((o) => o.value === S.mapName)) {
        const o = document.createElement('option');
        o.value = o.textContent = S.mapName;
        sel.appendChild(o);
    }
    sel.value = S.mapName;
}

function buildRequest(planner, params) {
    const info = plannerInfo(planner);
    const req = {map: S.mapName, planner, start: S.start, goal: S.goal};
    const seed = S.seed.trim();
    req.seed = /^\d+$/.test(seed) && Number.isSafeInteger(Number(seed)) ? Number(seed) : seed;
    req.smooth = S.smooth;
    if (S.inflate !== '')
        req.inflate = Number.isFinite(Number(S.inflate)) ? Number(S.inflate) : S.inflate;
    if (S.inflationRule !== 'overlap') req.inflation_rule = S.inflationRule;
    // The cost layer: numbers as numbers, anything else as typed (the server names what is wrong).
    for (const [k, v] of Object.entries(S.costs)) {
        if (v === '') continue;
        req[k] = k === 'costmap' || !Number.isFinite(Number(v)) ? v : Number(v);
    }
    const out = {};
    for (const [k, v] of Object.entries(params)) out[k] = paramJson(info, k, v);
    req.params = out;
    if (isColony(planner)) {
        const it = info.params.find((p) => p.key === 'iterations');
        const n = Number(params.iterations ?? (it ? it.default_value : MAX_FRAMES));
        req.trace = {
            every: Math.max(1, Math.ceil((Number.isFinite(n) ? n : MAX_FRAMES) / MAX_FRAMES))
        };
    }
    return req;
}

// Plans with planner/params; keep = add to the shown runs instead of replacing them.
export async function plan(keep, planner = S.plannerName, params = S.params) {
    if (!S.map) {
        showError('no map loaded');
        return false;
    }
    const req = buildRequest(planner, params);
    setBusy(1);
    try {
        const doc = await api('/api/plan', {
            method: 'POST',
            headers: {'Content-Type': 'application/json'},
            body: JSON.stringify(req),
        });
        if (!keep) {
            S.runs = [];
            setPlayer(null);
        }
        const run = {
            id: ++runCounter,
            planner: doc.planner || planner,
            seed: doc.seed,
            color: nextColor(),
            request: req,
            result: doc
        };
        S.runs.push(run);
        if (doc.iterations && doc.iterations.length) setPlayer(run);
        showError('');
        return true;
    } catch (e) {
        showError(e.message, e.status);
        return false;
    } finally {
        setBusy(-1);
        renderRuns();
        draw();
        updateUrl();
    }
}
