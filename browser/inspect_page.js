// What a reader sees on one page of the built book, measured in the page after MathJax has run.
// Called by test_book_in_browser.py as page.evaluate(<this file>); returns plain data.
async () => {
  const mathjax = window.MathJax && MathJax.startup ? MathJax : null;   // pages without math have none
  if (mathjax) await mathjax.startup.promise;
  const main = document.querySelector("main") || document.body;
  const vw = document.documentElement.clientWidth;
  const describe = (el) => {
    const id = el.id ? `#${el.id}` : "";
    const cls = typeof el.className === "string" && el.className ? `.${el.className.trim().split(/\s+/).slice(0, 2).join(".")}` : "";
    const text = (el.textContent || "").trim().replace(/\s+/g, " ").slice(0, 60);
    return `<${el.tagName.toLowerCase()}${id}${cls}> "${text}"`;
  };

  // 1. TeX left in the rendered text, outside code and typeset math.
  const skip = "pre, code, script, style, textarea, mjx-container, .highlight, .MathJax";
  const texPattern = /\$|\\[A-Za-z]{2,}|\\[()[\]]/;
  const tex = [];
  const walker = document.createTreeWalker(main, NodeFilter.SHOW_TEXT);
  for (let node = walker.nextNode(); node; node = walker.nextNode()) {
    const parent = node.parentElement;
    if (!parent || parent.closest(skip)) continue;
    const m = node.textContent.match(texPattern);
    if (m) {
      const at = Math.max(0, m.index - 30);
      tex.push(`${describe(parent.closest("p, li, td, div") || parent)}: ...${node.textContent.slice(at, m.index + 40).replace(/\s+/g, " ")}...`);
    }
  }

  // 2. Every equation with \tag{N} is a display that shows its label (N).
  const tags = [];
  let displays = 0;
  for (const item of mathjax ? mathjax.startup.document.math : []) {
    if (item.display) displays += 1;
    const tag = item.math.match(/\\tag\{([^}]*)\}/);
    if (!tag) continue;
    const root = item.typesetRoot;
    const label = root && root.querySelector("mjx-mlabeledtr, mjx-labels");
    const mml = mathjax.startup.toMML(item.root);
    const shown = label && label.getBoundingClientRect().width > 0 && mml.includes(`(${tag[1]})`);
    if (!item.display || !shown) tags.push(`(${tag[1]}) ${item.display ? "has no visible label" : "is typeset inline"}: ${item.math.slice(0, 70)}`);
  }

  // An equation number that Sphinx adds itself competes with the paper's \tag.
  for (const eqno of main.querySelectorAll("span.eqno")) tags.push(`Sphinx's own equation number ${eqno.textContent.trim()}`);

  // 3. Theorem boxes: the paper's equation number, and no competing number.
  const boxes = [];
  for (const box of main.querySelectorAll("div.proof[id]")) {
    if (box.classList.contains("admonition") && box.id === "proof") continue;
    const title = box.querySelector(".admonition-title");
    if (!title) continue;
    const text = title.textContent.replace(/\s+/g, " ").trim();
    const caption = title.querySelector(".caption-number");
    const competing = caption && /\d/.test(caption.textContent);
    const eq = box.id.match(/^eq-(\d+)$/);
    if (eq) {
      const numbers = (text.match(/\bEqs?\.? [\d ,and–-]+/) || [""])[0].match(/\d+/g) || [];
      if (!numbers.includes(eq[1])) boxes.push(`${box.id}: the title "${text}" does not show eq ${eq[1]}`);
    }
    if (competing) boxes.push(`${box.id}: the title "${text}" carries its own number "${caption.textContent.trim()}"`);
  }

  // 4. MathJax errors.
  const mathErrors = [...document.querySelectorAll("mjx-merror, [data-mjx-error]")].map(
    (e) => e.getAttribute("data-mjx-error") || e.textContent.slice(0, 80));

  // 5. Nothing overflows the viewport or is clipped, unless inside a horizontal scroll container.
  const overflow = [];
  const scrolls = (style) => ["auto", "scroll"].includes(style.overflowX);
  const clips = (style) => ["hidden", "clip"].includes(style.overflowX);
  for (const el of main.querySelectorAll("*")) {
    if (el.closest("mjx-assistive-mml")) continue;        // MathJax's hidden copy for screen readers
    if (!el.checkVisibility({ checkOpacity: true, checkVisibilityCSS: true })) continue;   // closed drawers
    const r = el.getBoundingClientRect();
    if (r.width === 0 || r.height === 0) continue;
    let problem = null;
    for (let a = el.parentElement; a && problem === null; a = a.parentElement) {
      const style = getComputedStyle(a);
      if (scrolls(style)) {           // a scroll box reaches what overflows to its right, not to its left
        problem = r.left < a.getBoundingClientRect().left - 1 ? "runs off the left of its scroll box" : false;
        break;
      }
      if (clips(style)) {
        const ar = a.getBoundingClientRect();
        if (r.left < ar.left - 1 || r.right > ar.right + 1) problem = "clipped by its container";
      }
      if (a === document.body) break;
    }
    if (problem === null && (r.left < -1 || r.right > vw + 1)) problem = `extends to ${Math.round(r.left)}..${Math.round(r.right)} px`;
    if (problem) overflow.push(`${describe(el)} ${problem}`);
  }
  const pageWidth = document.documentElement.scrollWidth;

  // 6. Figures: a real alt text, and at least 1.5 device pixels per CSS pixel.
  const figures = [];
  for (const img of main.querySelectorAll(".cell_output img, figure img, img.image")) {
    const alt = (img.getAttribute("alt") || "").trim();
    const shown = img.getBoundingClientRect().width;
    if (!alt || /\.(png|jpe?g|svg|gif|webp)\b/i.test(alt) || (!/\s/.test(alt) && alt.includes("/")))
      figures.push(`${img.getAttribute("src")}: alt text "${alt}"`);
    if (shown > 0 && img.naturalWidth / shown < 1.5)
      figures.push(`${img.getAttribute("src")}: ${img.naturalWidth} px shown at ${Math.round(shown)} CSS px`);
  }

  // 7. A proof cell and a numeric check never look alike: each carries its label.
  const cellLabels = [];
  for (const [tag, word] of [["tag_proof", "Symbolic proof"], ["tag_pairing", "Numeric check"]]) {
    for (const cell of main.querySelectorAll(`div.cell.${tag}`)) {
      const label = getComputedStyle(cell, "::before").content;
      if (!label.includes(word)) cellLabels.push(`${describe(cell)} has the label ${label}, not "${word}"`);
    }
  }

  // 8. One search field, not two.
  const searchFields = [...document.querySelectorAll(".search-button-field, form.bd-search")]
    .filter((e) => e.checkVisibility()).length;

  // 9. A link to a theorem box names the box: an unnumbered box cited without link text shows
  //    only its kind ("Theorem"), which tells the reader nothing.
  const bareRefs = [...main.querySelectorAll("a.reference")]
    .map((a) => a.textContent.trim())
    .filter((t) => /^(Theorem|Lemma|Proposition|Definition|Remark|Corollary|Claim|Proof|Example)\s*$/.test(t));

  // 10. Every formula keeps what a screen reader reads (MathJax 3's assistive MathML): beside the
  //     drawn formula, which is hidden from assistive technology, a <math> copy, hidden from the eye only.
  const assistive = [];
  const texOf = new Map([...(mathjax ? mathjax.startup.document.math : [])].map((item) => [item.typesetRoot, item.math]));
  for (const box of document.querySelectorAll("mjx-container")) {
    const drawn = box.querySelector(":scope > mjx-math");
    const copy = box.querySelector(":scope > mjx-assistive-mml");
    const math = copy && copy.querySelector(":scope > math");
    const style = copy && getComputedStyle(copy);
    const problem = !math || !math.textContent.trim() ? "has no assistive MathML"
      : (style.display === "none" || style.visibility === "hidden") && getComputedStyle(box).visibility === "visible"
        ? "hides its assistive MathML from screen readers"         // not when the whole formula is folded away
      : !drawn || drawn.getAttribute("aria-hidden") !== "true" ? "lets screen readers read the drawn formula too"
      : null;
    if (problem) assistive.push(`${(texOf.get(box) || box.textContent).trim().replace(/\s+/g, " ").slice(0, 60)} ${problem}`);
  }

  // 11. Everything else the old checks read.
  const errorBoxes = main.querySelectorAll(".system-message, .problematic").length;
  const typeset = document.querySelectorAll("mjx-container").length;
  const ledger = [...main.querySelectorAll("table tr")].map((tr) => {
    const first = tr.querySelector("td");
    return first ? first.textContent.trim() : null;
  }).filter((x) => x !== null);
  return { tex, tags, boxes, mathErrors, overflow: overflow.slice(0, 20), overflowCount: overflow.length,
           pageWidth, viewport: vw, figures, errorBoxes, cellLabels, searchFields, typeset, displays, ledger, bareRefs,
           assistive, text: main.innerText };
}
