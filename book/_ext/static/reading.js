// The book's reading aids (book/_ext/reading.py adds this module to every page).
// 1. A table or figure wider than its column scrolls in its own box: mark the box (reading.css draws a
//    shadow at the hidden edge) and say so in a line above it, since a phone shows no scrollbar.
// 2. A figure's picture opens alone when tapped or clicked, where a phone can zoom into it.

const BOXES = ".pst-scrollable-table-container, .cell_output .output.text_html, " +
              ".cell_output .output.text_markdown, figure";

function markWide() {
  for (const box of document.querySelectorAll(`.bd-article :is(${BOXES})`)) {
    if (box.querySelector(BOXES)) continue;  // the innermost box scrolls
    const wide = box.scrollWidth > box.clientWidth + 1;
    box.classList.toggle("pc-wide", wide);
    const hint = box.previousElementSibling;
    const hasHint = hint && hint.classList.contains("pc-scroll-hint");
    if (wide && !hasHint) {
      const line = document.createElement("p");
      line.className = "pc-scroll-hint";
      line.textContent = box.matches("figure")
        ? "Wider than the screen: swipe sideways, or tap the picture to open it alone ⇆"
        : "Wider than the column: scroll the table sideways ⇆";
      box.before(line);
    } else if (!wide && hasHint) {
      hint.remove();
    }
  }
}

function figuresOpenAlone() {
  for (const img of document.querySelectorAll(".bd-article figure img")) {
    if (img.closest("a")) continue;
    const link = document.createElement("a");
    link.href = img.getAttribute("src");
    link.className = "pc-figure-link";
    link.title = "Open the picture alone";
    img.replaceWith(link);
    link.append(img);
  }
}

function start() {
  figuresOpenAlone();
  markWide();
  window.addEventListener("resize", markWide);
  // MathJax and images change widths after load.
  window.addEventListener("load", markWide);
}

if (document.readyState === "loading") document.addEventListener("DOMContentLoaded", start);
else start();
