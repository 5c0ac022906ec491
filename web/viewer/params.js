// The planner's parameter form, built from its table in GET /api/planners: a field set away from
// its default is kept in S.params and sent, the others are left to the planner (a switch keeps
// implying its parameters; the fields show what it implies).
import {$, plannerInfo, S} from './state.js';
import {updateUrl} from './url.js';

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

export function buildParams() {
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
        label.title =
            `${p.description}${p.range_text ? ' ' + p.range_text : ''} (default ${p.default_text})`;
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
export function paramJson(info, key, text) {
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
