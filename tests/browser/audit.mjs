// Checks of the page as a whole that the lesson and phone tests share:
// axe-core's serious and critical findings, text set under a size, and
// controls smaller than a fingertip.
import { readFileSync } from 'node:fs';
import { createRequire } from 'node:module';

const require = createRequire(import.meta.url);
const AXE = readFileSync(require.resolve('axe-core/axe.min.js'), 'utf8');

/**
 * axe-core run over the page as it is (WCAG 2 A and AA, and best practice):
 * its serious and critical violations, one line per element, [] when none.
 */
export async function axeFindings(page) {
  if (!(await page.evaluate(() => typeof window.axe !== 'undefined'))) await page.evaluate(AXE);
  return page.evaluate(async () => {
    const result = await window.axe.run(document, { resultTypes: ['violations'] });
    return result.violations
      .filter((v) => v.impact === 'serious' || v.impact === 'critical')
      .flatMap((v) => v.nodes.map((n) => `${v.id} (${v.impact}): ${n.target.join(' ')}: ${n.failureSummary?.split('\n')[1]?.trim() ?? ''}`));
  });
}

/** Every visible element with text of its own set under `px` CSS pixels: "<tag.class> <size>px: <text>". */
export function textUnder(page, px) {
  return page.evaluate((min) => {
    const out = [];
    for (const el of document.querySelectorAll('body *')) {
      const own = [...el.childNodes].some((n) => n.nodeType === Node.TEXT_NODE && n.textContent.trim() !== '');
      if (!own || el.getClientRects().length === 0 || el.closest('.sr-only')) continue;
      const style = getComputedStyle(el);
      if (style.visibility === 'hidden') continue;
      const size = parseFloat(style.fontSize);
      if (size < min - 0.01) out.push(`${el.tagName.toLowerCase()}${el.className ? `.${String(el.className).split(' ')[0]}` : ''} ${size}px: ${el.textContent.trim().slice(0, 40)}`);
    }
    return out;
  }, px);
}

/**
 * Every visible control smaller than `px` in either direction (a checkbox or
 * radio counts by its label, which takes the tap): "<what> <w>x<h>".
 */
export function smallTargets(page, px) {
  return page.evaluate((min) => {
    const out = [];
    for (const el of document.querySelectorAll('button, select, input, summary, a[href], [role="button"]')) {
      if (el.getClientRects().length === 0 || el.closest('[hidden], .sr-only') || el.type === 'hidden') continue;
      // The file input lies invisible over its label, which looks like a button.
      const target = el.type === 'checkbox' || el.type === 'radio' || el.type === 'file' ? (el.closest('label') ?? (el.id && document.querySelector(`label[for="${el.id}"]`)) ?? el) : el;
      const r = target.getBoundingClientRect();
      if (r.width === 0 && r.height === 0) continue;
      if (r.height < min - 0.5 || r.width < min - 0.5) out.push(`${el.tagName.toLowerCase()}#${el.id || el.getAttribute('data-testid') || el.textContent.trim().slice(0, 20)} ${Math.round(r.width)}x${Math.round(r.height)}`);
    }
    return out;
  }, px);
}

/** Every visible element that reaches beyond the viewport's width (in a box of its own, not scrolled inside another): "<what> <left>..<right>". */
export function offScreen(page) {
  return page.evaluate(() => {
    const w = document.documentElement.clientWidth;
    const out = [];
    for (const el of document.querySelectorAll('body *')) {
      if (el.getClientRects().length === 0 || el.closest('.sr-only, .skip')) continue;
      const r = el.getBoundingClientRect();
      if (r.width === 0 || r.height === 0) continue;
      // Inside a box that scrolls or clips on its own (a code line, the points list), it is that box's business.
      let clipped = false;
      for (let p = el.parentElement; p && p !== document.body; p = p.parentElement) {
        const o = getComputedStyle(p).overflowX;
        if (o === 'auto' || o === 'scroll' || o === 'hidden' || o === 'clip') {
          clipped = true;
          break;
        }
      }
      if (clipped) continue;
      if (r.left < -0.5 || r.right > w + 0.5) out.push(`${el.tagName.toLowerCase()}#${el.id || el.getAttribute('data-testid') || ''}.${String(el.className).split(' ')[0]} ${Math.round(r.left)}..${Math.round(r.right)}`);
    }
    return out;
  });
}
