// saco viewer: plain JavaScript modules against the /api endpoints of `saco serve`
// (docs/viewer.md). This entry module restores the view from the URL, loads the planners and
// maps, plans when the URL names a map, and exposes window.sacoViewer, a small API for the
// browser tests. The state is state.js's S; each other module is one concern of the page.
import {loadMap, plan} from './actions.js';
import {api} from './api.js';
import {fillSelect, setupCanvas, setupControls} from './controls.js';
import {fitView} from './map-canvas.js';
import {buildParams} from './params.js';
import {$, BACKGROUND, CELL_RGB, COST_INPUTS, currentFrame, HEAT_RGB, plannerInfo, RUN_COLORS, S} from './state.js';
import {setBusy, showError} from './status.js';
import {parseCell, updateUrl} from './url.js';
import {canvasToCell, cellToCanvas} from './view.js';

async function init() {
    setupCanvas();
    setupControls();
    const q = new URLSearchParams(location.search);
    setBusy(1);
    try {
        const [p, m] = await Promise.all([api('/api/planners'), api('/api/maps')]);
        S.planners = p.planners || [];
        S.maps = m.maps || [];
    } catch (e) {
        showError(e.message, e.status);
        setBusy(-1);
        window.sacoViewer.ready = true;
        return;
    }
    setBusy(-1);
    fillSelect($('planner-select'), S.planners.map((p) => p.name));
    fillSelect($('map-select'), S.maps.map((m) => m.name));

    const planner = q.get('planner');
    if (planner) S.plannerName = planner;
    if (!plannerInfo(S.plannerName)) {
        if (planner)
            showError(`unknown planner '${planner}' in the URL`);
        else if (S.planners.length)
            S.plannerName = S.planners[0].name;
    }
    if (plannerInfo(S.plannerName)) $('planner-select').value = S.plannerName;
    if (q.has('seed')) S.seed = q.get('seed');
    if (q.has('smooth')) S.smooth = q.get('smooth');
    if (q.has('inflate')) S.inflate = q.get('inflate');
    if (q.has('inflation_rule')) S.inflationRule = q.get('inflation_rule');
    for (const [id, key] of COST_INPUTS) {
        if (q.has(key)) S.costs[key] = q.get(key);
        $(id).value = S.costs[key];
    }
    for (const [k, v] of q.entries())
        if (k.startsWith('param.')) S.params[k.slice(6)] = v;
    S.start = parseCell(q.get('start'));
    S.goal = parseCell(q.get('goal'));
    $('seed').value = S.seed;
    $('smooth').value = S.smooth;
    $('inflate').value = S.inflate;
    $('inflation-rule').value = S.inflationRule;
    buildParams();

    const mapName = q.get('map');
    if (mapName) {
        if (await loadMap(mapName, true)) {
            const compare = (q.get('compare') || '').split(',').filter(Boolean);
            let ok = true;
            for (const name of compare) ok = ok && (await plan(true, name, {}));
            if (ok) await plan(compare.length > 0);
        }
    } else if (S.maps.length) {
        await loadMap(S.maps[0].name, false);
    }
    updateUrl();
    window.sacoViewer.ready = true;
}

window.sacoViewer = {
    ready: false,
    cellToCanvas,
    canvasToCell,
    // A cell centre in viewport (client) coordinates, for mouse clicks.
    cellToClient(x, y) {
        const r = $('map-canvas').getBoundingClientRect();
        const [px, py] = cellToCanvas(x, y);
        return [r.left + px, r.top + py];
    },
    // The RGBA of the canvas at a CSS pixel (as drawn, device pixels).
    pixel(px, py) {
        const dpr = window.devicePixelRatio || 1;
        const d = $('map-canvas')
                      .getContext('2d')
                      .getImageData(Math.floor(px * dpr), Math.floor(py * dpr), 1, 1)
                      .data;
        return [d[0], d[1], d[2], d[3]];
    },
    colors: {cells: CELL_RGB, heat: HEAT_RGB, runs: RUN_COLORS, background: BACKGROUND},
    state() {
        const f = currentFrame();
        return {
            map: S.mapName,
            width: S.map ? S.map.width : 0,
            height: S.map ? S.map.height : 0,
            planner: S.plannerName,
            start: S.start,
            goal: S.goal,
            seed: S.seed,
            smooth: S.smooth,
            inflate: S.inflate,
            costs: {...S.costs},
            notes: [...$('run-notes').querySelectorAll('li')].map((li) => li.textContent),
            params: {...S.params},
            busy: S.busy > 0,
            view: {...S.view},
            player: S.player.run ?
                {run: S.player.run.id, frame: S.player.frame, iteration: f && f.iteration} :
                null,
            runs: S.runs.map((r) => ({
                                 id: r.id,
                                 planner: r.planner,
                                 seed: r.seed,
                                 color: r.color,
                                 request: r.request,
                                 result: r.result
                             })),
        };
    },
    plan,
    fitView,
};

// A module runs once the document is parsed; the check keeps it right if that ever changes.
if (document.readyState === 'loading')
    document.addEventListener('DOMContentLoaded', init);
else
    init();
