// The element that has the keyboard focus, after a key press in test_book_in_browser.py: where it is
// in the document and on the screen.  Called as page.evaluate(<this file>); returns plain data, or
// null when the focus is on no element.
() => {
  // Finish what the focus started (the skip link slides in, a button's ring fades in), so what is
  // measured is what stays on the screen.
  for (const a of document.getAnimations()) {
    if (Number.isFinite(a.effect?.getComputedTiming().endTime)) a.finish();
  }
  const el = document.activeElement;
  if (!el || el === document.body || el === document.documentElement) return null;
  const history = (window.hornFocused ||= []);
  const previous = history.at(-1);
  const order = !previous ? "first" : previous === el ? "same"
    : previous.compareDocumentPosition(el) & Node.DOCUMENT_POSITION_FOLLOWING ? "after" : "before";
  history.push(el);

  const kind = (e) => e.tagName.toLowerCase() + [...e.classList].sort().map((c) => `.${c}`).join("");
  const text = (el.getAttribute("aria-label") || el.getAttribute("title") || el.textContent || "").trim();
  const name = `<${kind(el)}> "${text.replace(/\s+/g, " ").slice(0, 50)}"`;

  // How it looks focused: its outline, shadow and colours, and those of its pseudo-elements.
  const looks = [el, "::before", "::after"].map((p) => {
    const s = p === el ? getComputedStyle(el) : getComputedStyle(el, p);
    return [s.outlineStyle, s.outlineWidth, s.outlineColor, s.outlineOffset, s.boxShadow, s.color,
            s.backgroundColor, s.textDecorationLine].join(" ");
  }).join("|");
  // The nearest box that clips what overflows it, which may clip a focus ring too.
  let clipper = el.parentElement;
  while (clipper && getComputedStyle(clipper).overflow === "visible") clipper = clipper.parentElement;

  const r = el.getBoundingClientRect();
  const vw = document.documentElement.clientWidth, vh = window.innerHeight, pad = 8;
  const x0 = Math.max(0, r.left - pad), y0 = Math.max(0, r.top - pad);
  const x1 = Math.min(vw, r.right + pad), y1 = Math.min(vh, r.bottom + pad);
  const onScreen = r.width > 0 && r.height > 0 && r.right > 0 && r.bottom > 0 && r.left < vw && r.top < vh;
  return {
    name, order,
    // What decides how its focus shows: the same kind of element, styled the same, in the same
    // kind of box, shows the same indicator.
    kind: [kind(el), el.parentElement ? kind(el.parentElement) : "", clipper ? kind(clipper) : "", looks].join(" / "),
    visible: el.checkVisibility({ checkOpacity: true, checkVisibilityCSS: true }),
    onScreen,
    clip: onScreen ? { x: x0, y: y0, width: x1 - x0, height: y1 - y0 } : null,
    skipLink: !!el.closest("#pst-skip-link"),
    inMain: !!el.closest("#main-content"),
  };
}
