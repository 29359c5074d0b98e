// The page's own words for what the server reports. The API's messages, hints and notes are
// written for the command line (they name options such as --object-height); on the page a person
// needs the name of the control to change (More options → Height). The server's JSON stays as it
// is for API clients: this file maps its error codes and fields, and rewrites the notes, here.
'use strict';

window.camrulerPageWords = (() => {
  // The control that sets each request field, as the page labels it.
  const CONTROL_OF_FIELD = {
    reference: 'Reference',
    units: 'Units',
    unit: 'Units',
    method: 'More options → Method',
    object_height_mm: 'More options → Height',
    detector: 'More options → Detector',
    full_resolution: 'More options → Full resolution',
    boxes: 'Box an object',
    corners: 'the outline’s corners',
  };

  // What to do about a field the server refused, in the page's words.
  const FIX_OF_FIELD = {
    reference: 'Choose a reference from the list, or enter its size in millimetres.',
    object_height_mm: 'Enter the objects’ height in millimetres (0 to 2000), or leave it empty for flat objects.',
    boxes: 'Press Box an object again and drag a box inside the photo.',
    corners: 'Drag each corner of the dashed outline onto a corner of the sheet.',
  };

  const SHOOTING_TIP = 'Lay the objects on a plain sheet of the chosen Reference size, on a darker ' +
                       'surface, with all four corners of the sheet in the photo.';

  // Command-line words inside a server text, and what the page says instead. Whole notes that
  // need other grammar come first; the phrase rules catch the same words in any other text.
  const REWRITES = [
    [/^objects flagged has_height look three-dimensional: their size is the silhouette footprint, too large; give --object-height MM to correct it$/,
     'Objects marked “has height” look three-dimensional: their size is their outline seen from the camera, too large. Enter their height in More options → Height to correct it.'],
    [/^measured on the photo decoded at half size \(over 8 megapixels\); full resolution \(--full-resolution\) uses every pixel$/,
     'Measured on the photo at half size (it has over 8 megapixels); More options → Full resolution uses every pixel.'],
    [/^disc reference: scale only/, 'Coin reference: scale only'],
    [/^bbox method \(the A4 paper\)/, 'Bounding boxes method (the A4 paper’s)'],
    [/^the sheet's corners were given by the user, not found in the photo$/,
     'The sheet’s corners are those of the outline you set, not found in the photo.'],
    [/ \(\S*@POSITION chooses another\)/, ''],
    [/; say which one is the reference with .*$/, ''],
    [/, or give its position after the diameter, e\.g\. \S+\)/, ')'],
    [/,? ?\(?confidence below the gate\)?/, ''],
    [/, below the gate/, ', too low to trust'],
    [/give X,Y,W,H inside it/, 'draw the box inside the photo'],
    [/\(--full-resolution\)/, '(More options → Full resolution)'],
    [/--full-resolution/, 'More options → Full resolution'],
    [/give --object-height MM/, 'enter the height in More options → Height'],
    [/--object-height( MM)?/, 'More options → Height'],
    [/--box( X,Y,W,H)?/, 'Box an object'],
    [/--min-confidence( \S+)?/, 'Measure with this outline'],
    [/--reference( \S+)?/, 'Reference'],
  ];

  function rewrite(text) {
    let s = String(text || '');
    for (const [pattern, words] of REWRITES) s = s.replace(pattern, words);
    return s;
  }

  function sentence(text) {
    const s = rewrite(text).trim();
    if (!s) return '';
    const first = s.charAt(0).toUpperCase() + s.slice(1);
    return /[.!?)]$/.test(first) ? first : `${first}.`;
  }

  // A failed request in the page's words: { text, hint }. `context` says what the page knows:
  // { coin: the reference is a coin, candidate: a doubtful outline is shown, confidence,
  //   clickedCoin: a coin was clicked, fileName, status, maxMb }.
  function failure(error, context = {}) {
    const code = error && error.code;
    const file = context.fileName ? `“${context.fileName}”` : 'The file';
    switch (code) {
      case 'no_reference':
        if (context.coin && context.clickedCoin) {
          return { text: 'No coin lies where you clicked.', hint: 'Click inside the coin that is the reference.' };
        }
        return context.coin
          ? { text: 'No coin found in the photo.',
              hint: 'Put the coin flat on a plain table, fully in view and apart from the objects, and check Reference → Diameter.' }
          : { text: 'No sheet found in the photo.', hint: `${SHOOTING_TIP} Check the Reference choice.` };
      case 'low_confidence':
        if (context.coin) {
          return { text: 'The coin found is not round enough to be the reference.',
                   hint: 'Photograph it from straight above, in even light, apart from the objects.' };
        }
        if (!context.candidate) return { text: 'No sheet found in the photo.', hint: `${SHOOTING_TIP} Check the Reference choice.` };
        return { text: `The dashed outline may not be the sheet (confidence ${Number(context.confidence).toFixed(2)}).`,
                 hint: 'If it fits the sheet, press “Measure with this outline”; drag its corners onto the sheet’s corners first if needed.' };
      case 'multiple_references':
        return { text: 'Two or more sheets were found.', hint: 'Leave exactly one sheet of the chosen Reference size in the photo.' };
      case 'partial_reference':
        return { text: 'The sheet is cut off by the edge of the photo.',
                 hint: 'Step back or zoom out so that all four corners of the sheet are in the photo.' };
      case 'ambiguous_reference':
        return { text: 'Several coins were found.', hint: 'Click the coin that is the reference on the photo.' };
      case 'invalid_box':
        // The server's message is "box N (X,Y WxH px) <what is wrong>: <what to do>".
        return { text: sentence(`The box you drew ${rewrite(error.message).replace(/^box \d+ \([^)]*\) /, '').replace(/:.*$/, '')}`),
                 hint: 'Press Box an object and drag a box around one object lying on the same table as the sheet, inside the photo.' };
      case 'bad_field': {
        const control = CONTROL_OF_FIELD[error.field];
        if (!control) break;
        return { text: `${control}: this value cannot be used.`,
                 hint: FIX_OF_FIELD[error.field] || `Choose another value in ${control}.` };
      }
      case 'invalid_input':
        return { text: 'These options cannot be used together.',
                 hint: 'Check Reference, Units and More options, then press Measure.' };
      case 'no_model':
        return { text: 'The server has no detector model loaded.', hint: 'Choose More options → Detector → No model.' };
      case 'empty_upload':
        return { text: `${file} is empty.`, hint: 'Choose a photo (JPEG, PNG or WebP).' };
      case 'unsupported_media_type':
      case 'missing_image':
        return { text: `${file} is not a photo that can be measured.`, hint: 'Choose a JPEG, PNG or WebP photo.' };
      case 'truncated_image':
        return { text: `${file} is cut short: part of the photo is missing.`,
                 hint: 'Copy the photo again from the phone or camera, then choose it here.' };
      case 'image_too_large':
        return { text: `${file} has too many pixels for this server.`,
                 hint: 'Choose a smaller photo (most phones have a lower-resolution setting).' };
      case 'busy':
        return { text: 'The server is busy with other photos.', hint: 'Press Measure again in a few seconds.' };
      case 'request_timeout':
        return { text: 'The photo took too long to reach the server.', hint: 'Check the connection (Wi-Fi), then press Measure.' };
      case 'internal_error':
        return { text: 'The server failed on this photo.', hint: 'Press Measure again; if it fails again, the server’s log says why.' };
      default:
        break;
    }
    if (context.status === 413) {
      return { text: `${file} is over the server’s upload limit${context.maxMb ? ` of ${context.maxMb} MB` : ''}.`,
               hint: 'Choose a smaller photo (most phones have a lower-resolution setting).' };
    }
    return { text: sentence((error && error.message) || `The server answered HTTP ${context.status}.`),
             hint: sentence(error && error.hint) };
  }

  // A note of the report in the page's words.
  function note(text) { return sentence(text); }

  return { failure, note, rewrite };
})();
