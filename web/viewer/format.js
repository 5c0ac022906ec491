// Numbers and text as the page shows them.

export function fmt(v, digits) {
    return typeof v === 'number' && Number.isFinite(v) ? v.toFixed(digits) : '-';
}

// Text made safe for innerHTML.
export function esc(s) {
    return s.replace(
        /[&<>"]/g, (c) => ({'&': '&amp;', '<': '&lt;', '>': '&gt;', '"': '&quot;'}[c]));
}
