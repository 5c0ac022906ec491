// saco viewer: plain JS against the /api endpoints of `saco serve` (docs/viewer.md).
// One state object S; every change redraws the canvas and rewrites the URL (history.replaceState),
// so a URL reproduces the view. window.sacoViewer is a small API for the browser tests.
(() => {
    'use strict';

    // Cell colours (RGB); viewer.css uses the same ones for the legend.
    const CELL_RGB = {
        '0': [255, 255, 255],  // free
        '1': [47, 54, 64],     // obstacle
        '2': [169, 204, 227],  // free as read, blocked by the inflation margin
        '3': [158, 158, 158],  // unknown
    };
    const HEAT_RGB = [255, 159, 28];
    // Run colours: none of them close to a cell colour or the heat colour.
    const RUN_COLORS =
        ['#d62728', '#1f77b4', '#2ca02c', '#9467bd', '#17becf', '#e377c2', '#8c564b'];
    const BACKGROUND = '#dfe4ea';
    const MAX_FRAMES = 100;  // trace frames requested per colony run

    const $ = (id) => document.getElementById(id);

    const S = {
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
        params: {},  // explicitly set parameters: key -> text
        runs: [],
        busy: 0,
        player: {run: null, frame: 0, timer: null},
        view: {scale: 1, ox: 0, oy: 0},
        clickMode: 'start',
    };
    let runCounter = 0;
    let mapImage = null;       // one pixel per cell
    let obstacleImage = null;  // obstacles only, drawn over the heat overlay
    let heatCache = {key: null, canvas: null};

    class ApiError extends Error {
        constructor(status, message) {
            super(message);
            this.status = status;
        }
    }

    async function api(path, options) {
        let res;
        try {
            res = await fetch(path, options);
        } catch (e) {
            throw new ApiError(0, 'the server is not reachable (' + e.message + ')');
        }
        const text = await res.text();
        let doc = null;
        try {
            doc = JSON.parse(text);
        } catch (e) {
            doc = null;
        }
        if (!res.ok) {
            const msg = doc && typeof doc.error === 'string' ? doc.error :
                                                               `${res.status} ${res.statusText}`;
            throw new ApiError(res.status, msg);
        }
        if (doc === null) throw new ApiError(res.status, 'the server answered without JSON');
        return doc;
    }

    function showError(msg, status) {
        const e = $('error');
        e.textContent = msg ? 'error: ' + msg : '';
        e.dataset.status = status ? String(status) : '';
        e.hidden = !msg;
    }

    function setBusy(delta) {
        S.busy += delta;
        $('busy').hidden = S.busy === 0;
        for (const id of ['run', 'add']) $(id).disabled = S.busy > 0;
    }

    // ---- planners and their parameters ----

    function plannerInfo(name) {
        return S.planners.find((p) => p.name === name) || null;
    }
    function isColony(name) {
        const p = plannerInfo(name);
        return !!(p && p.iterative);
    }

    function boolOf(text) {
        return text === true || text === 'true' || text === '1' || text === 1;
    }
    // The value a parameter shows when not set explicitly: implied by a set bool, else default.
    function impliedValues(info) {
        const implied = {};
        for (const p of info.params) {
            if (p.type !== 'bool') continue;
            const on = p.key in S.params ? boolOf(S.params[p.key]) : boolOf(p.default_value);
            const map = on ? p.implies_on : p.implies_off;
            // Only a bool set away from its default changes the others: the defaults already agree.
            if (!(p.key in S.params)) continue;
            for (const [k, v] of Object.entries(map || {})) implied[k] = v;
        }
        return implied;
    }
    function baseValue(p, implied) {
        const v = p.key in implied ? implied[p.key] : p.default_value;
        if (p.type === 'bool') return boolOf(v);
        if (p.type === 'choice') return String(v);
        return Number(v);
    }
    function sameValue(p, text, base) {
        if (p.type === 'bool') return boolOf(text) === base;
        if (p.type === 'choice') return String(text) === base;
        return text !== '' && Number(text) === base;
    }

    function buildParams() {
        const box = $('params');
        box.textContent = '';
        const info = plannerInfo(S.plannerName);
        $('planner-summary').textContent = info ? info.summary : '';
        if (!info) return;
        if (!info.params.length) {
            box.innerHTML = '<div class="hint">no parameters</div>';
            return;
        }
        const implied = impliedValues(info);
        for (const p of info.params) {
            const row = document.createElement('div');
            row.className = 'param ' + p.type;
            row.dataset.key = p.key;
            const label = document.createElement('label');
            label.htmlFor = 'param-' + p.key;
            const name = document.createElement('span');
            name.textContent = p.key;
            label.appendChild(name);
            label.title = `${p.description}${p.range_text ? ' ' + p.range_text : ''} (default ${
                p.default_text})`;
            let input;
            const explicit = p.key in S.params;
            const base = baseValue(p, implied);
            if (p.type === 'choice') {
                input = document.createElement('select');
                for (const c of p.choices) {
                    const o = document.createElement('option');
                    o.value = o.textContent = c;
                    input.appendChild(o);
                }
                input.value = explicit ? S.params[p.key] : base;
            } else if (p.type === 'bool') {
                input = document.createElement('input');
                input.type = 'checkbox';
                input.checked = explicit ? boolOf(S.params[p.key]) : base;
            } else {
                input = document.createElement('input');
                input.type = 'number';
                if (p.min !== undefined && p.min !== null) input.min = p.min;
                if (p.max !== undefined && p.max !== null) input.max = p.max;
                input.step = p.type === 'int' ? '1' : 'any';
                input.value = explicit ? S.params[p.key] : String(base);
            }
            input.id = 'param-' + p.key;
            input.dataset.key = p.key;
            input.title = label.title;
            row.classList.toggle('changed', explicit);
            input.addEventListener('change', () => onParamChange(p, input));
            row.appendChild(label);
            row.appendChild(input);
            box.appendChild(row);
        }
    }

    function onParamChange(p, input) {
        const info = plannerInfo(S.plannerName);
        const text = p.type === 'bool' ? String(input.checked) : input.value;
        delete S.params[p.key];
        const base = baseValue(p, impliedValues(info));
        if (!sameValue(p, text, base) && text !== '') S.params[p.key] = text;
        buildParams();  // implied values of the others may change
        updateUrl();
    }

    // Parameter text -> the JSON value /api/plan takes (bad text is sent as is: the server names
    // it).
    function paramJson(info, key, text) {
        const p = info && info.params.find((q) => q.key === key);
        const type = p ? p.type : 'unknown';
        if (type === 'bool') {
            if (['true', '1'].includes(text)) return true;
            if (['false', '0'].includes(text)) return false;
            return text;
        }
        if (type === 'choice') return text;
        const n = Number(text);
        if (text.trim() !== '' && Number.isFinite(n)) return n;
        return text;
    }

    // ---- map ----

    function mapPath(name) {
        return '/api/maps/' + name.split('/').map(encodeURIComponent).join('/');
    }

    async function loadMap(name, keepEndpoints) {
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
            const inside = (c) =>
                c && c[0] >= 0 && c[1] >= 0 && c[0] < doc.width && c[1] < doc.height;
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

    function buildMapImages() {
        const {width: w, height: h, cells} = S.map;
        mapImage = document.createElement('canvas');
        obstacleImage = document.createElement('canvas');
        mapImage.width = obstacleImage.width = w;
        mapImage.height = obstacleImage.height = h;
        const a = mapImage.getContext('2d').createImageData(w, h);
        const b = obstacleImage.getContext('2d').createImageData(w, h);
        for (let i = 0; i < w * h; i++) {
            const ch = cells[i];
            const rgb = CELL_RGB[ch] || CELL_RGB['1'];
            a.data.set(rgb, 4 * i);
            a.data[4 * i + 3] = 255;
            if (ch !== '0') {
                b.data.set(rgb, 4 * i);
                b.data[4 * i + 3] = 255;
            }
        }
        mapImage.getContext('2d').putImageData(a, 0, 0);
        obstacleImage.getContext('2d').putImageData(b, 0, 0);
        heatCache = {key: null, canvas: null};
    }

    // ---- view: cell <-> canvas (CSS pixels from the canvas' top-left corner) ----

    function cellToCanvas(x, y) {
        const v = S.view;
        return [v.ox + (x + 0.5) * v.scale, v.oy + (y + 0.5) * v.scale];
    }
    function canvasToCell(px, py) {
        const v = S.view;
        return [Math.floor((px - v.ox) / v.scale), Math.floor((py - v.oy) / v.scale)];
    }
    function canvasSize() {
        const c = $('map-canvas');
        return [c.clientWidth, c.clientHeight];
    }
    function fitView() {
        if (!S.map) return;
        const [cw, ch] = canvasSize();
        const scale = Math.max(1e-3, Math.min(cw / S.map.width, ch / S.map.height) * 0.96);
        S.view = {scale, ox: (cw - S.map.width * scale) / 2, oy: (ch - S.map.height * scale) / 2};
        draw();
    }
    function zoomAt(px, py, factor) {
        const v = S.view;
        const scale = Math.min(400, Math.max(0.01, v.scale * factor));
        const f = scale / v.scale;
        S.view = {scale, ox: px - (px - v.ox) * f, oy: py - (py - v.oy) * f};
        draw();
    }

    // ---- drawing ----

    function resizeCanvas() {
        const c = $('map-canvas');
        const dpr = window.devicePixelRatio || 1;
        const w = Math.max(1, Math.round(c.clientWidth * dpr));
        const h = Math.max(1, Math.round(c.clientHeight * dpr));
        if (c.width !== w || c.height !== h) {
            c.width = w;
            c.height = h;
        }
    }

    function polyline(ctx, pts, color, width, dash) {
        if (!pts || !pts.length) return;
        ctx.beginPath();
        pts.forEach(([x, y], i) => {
            const [px, py] = cellToCanvas(x, y);
            if (i)
                ctx.lineTo(px, py);
            else
                ctx.moveTo(px, py);
        });
        if (pts.length === 1) {
            const [px, py] = cellToCanvas(pts[0][0], pts[0][1]);
            ctx.lineTo(px + 0.01, py);
        }
        ctx.strokeStyle = color;
        ctx.lineWidth = width;
        ctx.lineJoin = 'round';
        ctx.lineCap = 'round';
        ctx.setLineDash(dash || []);
        ctx.stroke();
        ctx.setLineDash([]);
    }

    function heatCanvas(ph) {
        const key = ph;
        if (heatCache.key === key) return heatCache.canvas;
        const c = document.createElement('canvas');
        c.width = ph.width;
        c.height = ph.height;
        const ctx = c.getContext('2d');
        const img = ctx.createImageData(ph.width, ph.height);
        const max = ph.max > 0 ? ph.max : 1;
        for (let i = 0; i < ph.width * ph.height; i++) {
            const t = Math.max(0, Math.min(1, ph.values[i] / max));
            img.data.set(HEAT_RGB, 4 * i);
            img.data[4 * i + 3] = Math.round(Math.sqrt(t) * 170);
        }
        ctx.putImageData(img, 0, 0);
        heatCache = {key, canvas: c};
        return c;
    }

    // The block side of a downsampled field: the smallest b with ceil(w / b) x ceil(h / b) = its
    // size.
    function heatBlock(ph, w, h) {
        const fits = (b) => Math.ceil(w / b) === ph.width && Math.ceil(h / b) === ph.height;
        const guess = Math.max(1, Math.ceil(Math.max(w, h) / Math.max(ph.width, ph.height)));
        for (let b = Math.max(1, guess - 2); b <= guess + 2; b++)
            if (fits(b)) return b;
        return Math.max(w / ph.width, h / ph.height);  // not a block field: stretch it over the map
    }

    function currentFrame() {
        const r = S.player.run;
        if (!r) return null;
        return r.result.iterations[S.player.frame] || null;
    }

    function draw() {
        const c = $('map-canvas');
        resizeCanvas();
        const ctx = c.getContext('2d');
        const dpr = window.devicePixelRatio || 1;
        ctx.setTransform(dpr, 0, 0, dpr, 0, 0);
        const [cw, ch] = canvasSize();
        ctx.fillStyle = BACKGROUND;
        ctx.fillRect(0, 0, cw, ch);
        if (!S.map || !mapImage) return;
        const {scale, ox, oy} = S.view;
        const W = S.map.width * scale;
        const H = S.map.height * scale;
        ctx.imageSmoothingEnabled = false;
        ctx.drawImage(mapImage, ox, oy, W, H);

        const frame = currentFrame();
        if (frame && frame.pheromone && $('show-heat').checked) {
            // One pheromone value per square block of cells, the last blocks past the map's edge.
            const ph = frame.pheromone;
            const b = heatBlock(ph, S.map.width, S.map.height);
            ctx.save();
            ctx.beginPath();
            ctx.rect(ox, oy, W, H);
            ctx.clip();
            ctx.drawImage(heatCanvas(ph), ox, oy, ph.width * b * scale, ph.height * b * scale);
            ctx.restore();
            ctx.drawImage(obstacleImage, ox, oy, W, H);
        }
        if (scale >= 10) {
            // Cell borders: thin, so a cell centre keeps its colour.
            ctx.strokeStyle = 'rgba(0,0,0,0.08)';
            ctx.lineWidth = 1;
            ctx.beginPath();
            for (let x = 0; x <= S.map.width; x++) {
                ctx.moveTo(ox + x * scale, oy);
                ctx.lineTo(ox + x * scale, oy + H);
            }
            for (let y = 0; y <= S.map.height; y++) {
                ctx.moveTo(ox, oy + y * scale);
                ctx.lineTo(ox + W, oy + y * scale);
            }
            ctx.stroke();
        }

        const width = Math.max(2, Math.min(10, scale * 0.3));
        for (const run of S.runs) {
            const res = run.result;
            if (run === S.player.run && frame) {
                polyline(ctx, frame.best_path, run.color, width);
                if (S.player.frame === res.iterations.length - 1) {
                    polyline(ctx, res.waypoints, run.color, width * 0.6, [width * 1.5, width]);
                }
                continue;
            }
            polyline(ctx, res.path, run.color, width);
            if (res.smoothing !== 'none')
                polyline(ctx, res.waypoints, run.color, width * 0.6, [width * 1.5, width]);
        }

        const r = Math.max(4, Math.min(12, scale * 0.4));
        const marker = (cell, fill, ring) => {
            if (!cell) return;
            const [px, py] = cellToCanvas(cell[0], cell[1]);
            ctx.beginPath();
            ctx.arc(px, py, r, 0, 2 * Math.PI);
            ctx.fillStyle = fill;
            ctx.fill();
            ctx.lineWidth = Math.max(2, r * 0.35);
            ctx.strokeStyle = ring;
            ctx.stroke();
        };
        marker(S.start, '#ffffff', '#000000');
        marker(S.goal, '#000000', '#ffffff');
    }

    // ---- runs and the metrics table ----

    function fmt(v, digits) {
        return typeof v === 'number' && Number.isFinite(v) ? v.toFixed(digits) : '-';
    }

    function renderRuns() {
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
                [
                    'swatch', `<span class="swatch" style="background:${run.color}"></span>`,
                    run.color
                ],
                ['planner', esc(res.planner), res.planner],
                ['seed', esc(String(res.seed)), res.seed],
                ['status', esc(res.status), res.status],
                ['length', fmt(m.length, 2), m.length],
                ['inflection_points', m.inflection_points ?? '-', m.inflection_points],
                ['turning', fmt(m.turn_deg, 1), m.turn_deg],
                ['min_clearance', fmt(m.min_clearance, 2), m.min_clearance],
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
    }

    function esc(s) {
        return s.replace(
            /[&<>"]/g, (c) => ({'&': '&amp;', '<': '&lt;', '>': '&gt;', '"': '&quot;'}[c]));
    }

    function lastColonyRun() {
        for (let i = S.runs.length - 1; i >= 0; i--) {
            const it = S.runs[i].result.iterations;
            if (it && it.length) return S.runs[i];
        }
        return null;
    }

    function nextColor() {
        const used = new Set(S.runs.map((r) => r.color));
        return RUN_COLORS.find((c) => !used.has(c)) ||
            RUN_COLORS[S.runs.length % RUN_COLORS.length];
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
    async function plan(keep, planner = S.plannerName, params = S.params) {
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

    // ---- colony player ----

    function setPlayer(run) {
        stopPlaying();
        S.player.run = run;
        S.player.frame = run ? run.result.iterations.length - 1 : 0;
        renderPlayer();
    }

    function stopPlaying() {
        if (S.player.timer) clearInterval(S.player.timer);
        S.player.timer = null;
        $('player-play').innerHTML = '&#9654;';
    }

    function stepPlayer(delta) {
        const r = S.player.run;
        if (!r) return;
        const n = r.result.iterations.length;
        S.player.frame = Math.max(0, Math.min(n - 1, S.player.frame + delta));
        renderPlayer();
        draw();
    }

    function togglePlay() {
        const r = S.player.run;
        if (!r) return;
        if (S.player.timer) {
            stopPlaying();
            return;
        }
        if (S.player.frame >= r.result.iterations.length - 1) S.player.frame = 0;
        $('player-play').innerHTML = '&#10074;&#10074;';
        S.player.timer = setInterval(() => {
            if (S.player.frame >= r.result.iterations.length - 1)
                stopPlaying();
            else
                stepPlayer(1);
        }, 120);
        renderPlayer();
        draw();
    }

    function renderPlayer() {
        const r = S.player.run;
        $('player').hidden = !r;
        if (!r) return;
        const its = r.result.iterations;
        const f = its[S.player.frame];
        const slider = $('player-slider');
        slider.max = String(its.length - 1);
        slider.value = String(S.player.frame);
        const label = $('iter-label');
        label.dataset.iteration = String(f.iteration);
        label.dataset.frame = String(S.player.frame);
        label.textContent = `${r.planner}: iteration ${f.iteration} / ${
            its[its.length - 1].iteration}, best ${fmt(f.best_length, 2)}`;
        drawConvergence(r, S.player.frame);
    }

    function drawConvergence(run, frameIndex) {
        const svg = $('convergence');
        const W = 320, H = 150, L = 46, R = 8, T = 10, B = 26;
        const its = run.result.iterations;
        const trace = Array.isArray(run.result.trace) ? run.result.trace : [];
        const ys = its.map((f) => f.best_length)
                       .concat(trace.map((t) => t.best_length))
                       .filter((v) => typeof v === 'number');
        const x0 = Math.min(its[0].iteration, trace.length ? trace[0].iteration : Infinity);
        const x1 = Math.max(its[its.length - 1].iteration, x0 + 1);
        let y0 = ys.length ? Math.min(...ys) : 0;
        let y1 = ys.length ? Math.max(...ys) : 1;
        if (y1 - y0 < 1e-9) {
            y0 -= 1;
            y1 += 1;
        }
        const sx = (x) => L + ((x - x0) / (x1 - x0)) * (W - L - R);
        const sy = (y) => T + (1 - (y - y0) / (y1 - y0)) * (H - T - B);
        const line = (pts) => pts.filter((p) => typeof p[1] === 'number')
                                  .map((p) => `${sx(p[0]).toFixed(1)},${sy(p[1]).toFixed(1)}`)
                                  .join(' ');
        const cur = its[frameIndex];
        const parts = [
            `<line x1="${L}" y1="${H - B}" x2="${W - R}" y2="${H - B}" stroke="#889"/>`,
            `<line x1="${L}" y1="${T}" x2="${L}" y2="${H - B}" stroke="#889"/>`,
            `<text x="${L - 4}" y="${T + 8}" font-size="10" text-anchor="end">${fmt(y1, 2)}</text>`,
            `<text x="${L - 4}" y="${H - B}" font-size="10" text-anchor="end">${fmt(y0, 2)}</text>`,
            `<text x="${L}" y="${H - B + 12}" font-size="10">${x0}</text>`,
            `<text x="${W - R}" y="${H - B + 12}" font-size="10" text-anchor="end">${x1}</text>`,
            `<text x="${(L + W - R) / 2}" y="${
                H - 2}" font-size="10" text-anchor="middle">iteration</text>`,
            `<polyline class="iteration-best" fill="none" stroke="#b8c0cc" stroke-width="1" points="${
                line(trace.map((t) => [t.iteration, t.best_length]))}"/>`,
            `<polyline class="best-so-far" fill="none" stroke="${
                run.color}" stroke-width="2" points="${
                line(its.map((f) => [f.iteration, f.best_length]))}"/>`,
            `<line class="current" data-iteration="${cur.iteration}" x1="${
                sx(cur.iteration)}" y1="${T}" x2="${sx(cur.iteration)}" y2="${
                H - B}" stroke="#000" stroke-dasharray="3,2"/>`,
        ];
        if (typeof cur.best_length === 'number') {
            parts.push(`<circle cx="${sx(cur.iteration)}" cy="${sy(cur.best_length)}" r="3" fill="${
                run.color}"/>`);
        }
        parts.push(`<title>best length so far (colour) and per iteration (grey)</title>`);
        svg.innerHTML = parts.join('');
    }

    // ---- URL state ----

    function runsToCompare() {
        const names = S.runs.map((r) => r.planner);
        const last = S.runs[S.runs.length - 1];
        if (last && last.planner === S.plannerName) names.pop();
        return names;
    }

    function updateUrl() {
        const q = new URLSearchParams();
        if (S.mapName) q.set('map', S.mapName);
        q.set('planner', S.plannerName);
        if (S.start) q.set('start', S.start.join(','));
        if (S.goal) q.set('goal', S.goal.join(','));
        q.set('seed', S.seed);
        if (S.smooth !== 'prune') q.set('smooth', S.smooth);
        if (S.inflate !== '') q.set('inflate', S.inflate);
        if (S.inflationRule !== 'overlap') q.set('inflation_rule', S.inflationRule);
        for (const [k, v] of Object.entries(S.params)) q.set('param.' + k, v);
        const compare = runsToCompare();
        if (compare.length) q.set('compare', compare.join(','));
        const text = q.toString().replace(/%2F/gi, '/').replace(/%2C/gi, ',');
        history.replaceState(null, '', location.pathname + '?' + text);
    }

    function parseCell(text) {
        if (!text) return null;
        const m = /^\s*(-?\d+)\s*,\s*(-?\d+)\s*$/.exec(text);
        return m ? [Number(m[1]), Number(m[2])] : null;
    }

    function renderEndpoints() {
        $('start-label').textContent = S.start ? `(${S.start.join(', ')})` : '-';
        $('goal-label').textContent = S.goal ? `(${S.goal.join(', ')})` : '-';
    }

    // ---- events ----

    function setupCanvas() {
        const c = $('map-canvas');
        let drag = null;
        const local = (e) => {
            const r = c.getBoundingClientRect();
            return [e.clientX - r.left, e.clientY - r.top];
        };
        c.addEventListener('pointerdown', (e) => {
            if (e.button !== 0) return;
            drag = {x: e.clientX, y: e.clientY, ox: S.view.ox, oy: S.view.oy, moved: false};
            c.setPointerCapture(e.pointerId);
        });
        c.addEventListener('pointermove', (e) => {
            const [px, py] = local(e);
            if (S.map) {
                const [x, y] = canvasToCell(px, py);
                const inside = x >= 0 && y >= 0 && x < S.map.width && y < S.map.height;
                const kinds =
                    {'0': 'free', '1': 'obstacle', '2': 'inflation margin', '3': 'unknown'};
                $('hover-cell').textContent =
                    inside ? `(${x}, ${y}) ${kinds[S.map.cells[y * S.map.width + x]] || ''}` : '';
            }
            if (!drag) return;
            const dx = e.clientX - drag.x, dy = e.clientY - drag.y;
            if (Math.abs(dx) + Math.abs(dy) > 3) drag.moved = true;
            if (drag.moved) {
                S.view.ox = drag.ox + dx;
                S.view.oy = drag.oy + dy;
                draw();
            }
        });
        c.addEventListener('pointerup', (e) => {
            if (!drag) return;
            const moved = drag.moved;
            drag = null;
            if (moved || !S.map) return;
            const [px, py] = local(e);
            const [x, y] = canvasToCell(px, py);
            if (x < 0 || y < 0 || x >= S.map.width || y >= S.map.height) return;
            if (e.shiftKey || S.clickMode === 'goal')
                S.goal = [x, y];
            else
                S.start = [x, y];
            renderEndpoints();
            draw();
            updateUrl();
        });
        c.addEventListener('pointercancel', () => (drag = null));
        c.addEventListener('wheel', (e) => {
            e.preventDefault();
            const [px, py] = local(e);
            zoomAt(px, py, Math.exp(-e.deltaY * 0.0015));
        }, {passive: false});
        const centre = () => canvasSize().map((v) => v / 2);
        $('zoom-in').addEventListener('click', () => zoomAt(...centre(), 1.25));
        $('zoom-out').addEventListener('click', () => zoomAt(...centre(), 0.8));
        $('zoom-fit').addEventListener('click', fitView);
        let fitted = false;
        new ResizeObserver(() => {
            if (!fitted && S.map) {
                fitted = true;
                fitView();
            } else {
                draw();
            }
        }).observe(c);
    }

    function setupControls() {
        $('map-select').addEventListener('change', (e) => loadMap(e.target.value, false));
        $('inflate').addEventListener('change', (e) => {
            S.inflate = e.target.value.trim();
            if (S.mapName) loadMap(S.mapName, true);
        });
        $('inflation-rule').addEventListener('change', (e) => {
            S.inflationRule = e.target.value;
            if (S.mapName) loadMap(S.mapName, true);
        });
        $('planner-select').addEventListener('change', (e) => {
            S.plannerName = e.target.value;
            S.params = {};
            buildParams();
            updateUrl();
        });
        $('params-reset').addEventListener('click', (e) => {
            e.preventDefault();
            S.params = {};
            buildParams();
            updateUrl();
        });
        $('seed').addEventListener('change', (e) => {
            S.seed = e.target.value.trim();
            updateUrl();
        });
        $('smooth').addEventListener('change', (e) => {
            S.smooth = e.target.value;
            updateUrl();
        });
        for (const id of ['mode-start', 'mode-goal']) {
            $(id).addEventListener('change', (e) => (S.clickMode = e.target.value));
        }
        $('run').addEventListener('click', () => plan(false));
        $('add').addEventListener('click', () => plan(true));
        $('clear').addEventListener('click', () => {
            S.runs = [];
            setPlayer(null);
            renderRuns();
            draw();
            updateUrl();
        });
        $('player-back').addEventListener('click', () => {
            stopPlaying();
            stepPlayer(-1);
        });
        $('player-step').addEventListener('click', () => {
            stopPlaying();
            stepPlayer(1);
        });
        $('player-play').addEventListener('click', togglePlay);
        $('player-slider').addEventListener('input', (e) => {
            stopPlaying();
            S.player.frame = Number(e.target.value);
            renderPlayer();
            draw();
        });
        $('show-heat').addEventListener('change', draw);
    }

    function fillSelect(sel, names) {
        sel.textContent = '';
        for (const n of names) {
            const o = document.createElement('option');
            o.value = o.textContent = n;
            sel.appendChild(o);
        }
    }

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

    if (document.readyState === 'loading')
        document.addEventListener('DOMContentLoaded', init);
    else
        init();
})();
