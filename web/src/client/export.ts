// Downloads for the classroom: a chart's data as CSV (Figure 11's fitness
// curves) and pictures as PNG (Figures 12 and 13). `toCsv` is pure
// (tests/web/playback.test.ts checks it with the rest of the classroom logic).

/** A CSV text: a header row, then one row per entry; numbers written in full, non-finite ones empty. */
export function toCsv(columns: readonly string[], rows: readonly (readonly (number | string | null | undefined)[])[]): string {
  const cell = (v: number | string | null | undefined) => {
    if (typeof v === 'number') return Number.isFinite(v) ? String(v) : '';
    if (v === null || v === undefined) return '';
    return /[",\n]/.test(v) ? `"${v.replace(/"/g, '""')}"` : v;
  };
  return [columns.map(cell).join(','), ...rows.map((r) => r.map(cell).join(','))].join('\n') + '\n';
}

/** Starts a download of `href` (an object URL or a data URL) as `filename`. */
export function downloadHref(filename: string, href: string): void {
  const a = document.createElement('a');
  a.href = href;
  a.download = filename;
  a.rel = 'noopener';
  a.style.display = 'none';
  document.body.append(a);
  a.click();
  a.remove();
}

/** Starts a download of `text` as `filename`. */
export function downloadText(filename: string, text: string, type: string): void {
  const url = URL.createObjectURL(new Blob([text], { type }));
  downloadHref(filename, url);
  // The click has handed the URL to the download; free it once it has been read.
  setTimeout(() => URL.revokeObjectURL(url), 10_000);
}

/**
 * Puts an "Export CSV" button after a chart's container (in its figure): a
 * download of `rows()` with `columns` as `filename`. Disabled while there is no data.
 */
export function addCsvExport(container: HTMLElement, columns: readonly string[], rows: () => readonly (readonly number[])[], filename: string, testid: string): { refresh(): void } {
  const button = document.createElement('button');
  button.type = 'button';
  button.className = 'export-csv';
  button.textContent = 'Export CSV';
  button.setAttribute('data-testid', testid);
  button.title = `Download the chart's data, one row a generation: ${columns.join(', ')}`;
  button.addEventListener('click', () => downloadText(filename, toCsv(columns, rows()), 'text/csv'));
  (container.closest('figure') ?? container.parentElement ?? container).append(button);
  const refresh = () => {
    button.disabled = rows().length === 0;
  };
  refresh();
  return { refresh };
}
