// The view in the URL: every choice is written with history.replaceState as it changes, so a URL
// reproduces the view (viewer.js reads it back on load).
import {S} from './state.js';

// Planners of the shown runs but the last one when that is the form's planner (planned last).
function runsToCompare() {
    const names = S.runs.map((r) => r.planner);
    const last = S.runs[S.runs.length - 1];
    if (last && last.planner === S.plannerName) names.pop();
    return names;
}

export function updateUrl() {
    const q = new URLSearchParams();
    if (S.mapName) q.set('map', S.mapName);
    q.set('planner', S.plannerName);
    if (S.start) q.set('start', S.start.join(','));
    if (S.goal) q.set('goal', S.goal.join(','));
    q.set('seed', S.seed);
    if (S.smooth !== 'prune') q.set('smooth', S.smooth);
    if (S.inflate !== '') q.set('inflate', S.inflate);
    if (S.inflationRule !== 'overlap') q.set('inflation_rule', S.inflationRule);
    for (const [k, v] of Object.entries(S.costs))
        if (v !== '') q.set(k, v);
    for (const [k, v] of Object.entries(S.params)) q.set('param.' + k, v);
    const compare = runsToCompare();
    if (compare.length) q.set('compare', compare.join(','));
    const text = q.toString().replace(/%2F/gi, '/').replace(/%2C/gi, ',');
    history.replaceState(null, '', location.pathname + '?' + text);
}

export function parseCell(text) {
    if (!text) return null;
    const m = /^\s*(-?\d+)\s*,\s*(-?\d+)\s*$/.exec(text);
    return m ? [Number(m[1]), Number(m[2])] : null;
}
