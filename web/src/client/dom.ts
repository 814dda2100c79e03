// What every panel needs from the page: its elements by id, and numbers shown
// as text with a dash where there is no number yet.

/** The page's element `#id`; a page without it is a build error, said in one line. */
export function element<T extends HTMLElement>(id: string): T {
  const el = document.getElementById(id);
  if (!el) throw new Error(`the page has no #${id}`);
  return el as T;
}

/** `x` with `digits` decimals, or "–" when there is no finite number to show. */
export function fmt(x: number | null | undefined, digits = 3): string {
  return x !== null && x !== undefined && Number.isFinite(x) ? x.toFixed(digits) : '–';
}
