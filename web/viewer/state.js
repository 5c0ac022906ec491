// The page's one state object S and the constants every module draws with. Every change to S is
// followed by a redraw (map-canvas.js) and a rewrite of the URL (url.js), so a URL reproduces the
// view.

// Cell colours (RGB); viewer.css uses the same ones for the legend.
export const CELL_RGB = {
    '0': [255, 255, 255],  // free
    '1': [47, 54, 64],     // obstacle
    '2': [169, 204, 227],  // free as read, blocked by the inflation margin
    '3': [158, 158, 158],  // unknown
};
export const HEAT_RGB = [255, 159, 28];
// Run colours: none of them close to a cell colour or the heat colour.
export const RUN_COLORS =
    ['#d62728', '#1f77b4', '#2ca02c', '#9467bd', '#17becf', '#e377c2', '#8c564b'];
export const BACKGROUND = '#dfe4ea';
export const MAX_FRAMES = 100;  // trace frames requested per colony run

export const $ = (id) => document.getElementById(id);

// The cost inputs: [element id, plan request key (also the URL's)].
export const COST_INPUTS = [
    ['inflation-radius', 'inflation_radius'],
    ['cost-scaling-factor', 'cost_scaling_factor'],
    ['costmap', 'costmap'],
    ['cost-travel-multiplier', 'cost_travel_multiplier'],
];

export const S = {
    planners: [],
    maps: [],
    map: null,  // the GET /api/maps/NAME document
    mapName: '',
    plannerName: 'saco',
    start: null,
    goal: null,
    seed: '1',
    smooth: 'prune',
    inflate: '',  // '' = the map's own margin (a scene's), else cells
    inflationRule: 'overlap',
    // The cost layer of each plan ('' = none / the server's default), as typed.
    costs: {inflation_radius: '', cost_scaling_factor: '', costmap: '', cost_travel_multiplier: ''},
    params: {},  // explicitly set parameters: key -> text
    runs: [],
    busy: 0,
    player: {run: null, frame: 0, timer: null},
    view: {scale: 1, ox: 0, oy: 0},
    clickMode: 'start',
};

export function plannerInfo(name) {
    return S.planners.find((p) => p.name === name) || null;
}
// A colony planner by its declared trait (GET /api/planners), never by its name.
export function isColony(name) {
    const p = plannerInfo(name);
    return !!(p && p.iterative);
}

// The colony player's frame on show, or null.
export function currentFrame() {
    const r = S.player.run;
    if (!r) return null;
    return r.result.iterations[S.player.frame] || null;
}
