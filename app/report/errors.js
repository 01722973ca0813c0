// The first script of every report page (report.html, sweep_report.html): it
// collects the errors of every later one for the page's self-check. A file, not
// inline: the pages' Content-Security-Policy allows scripts from files only.
window.QUADSIM_ERRORS = [];
// Errors after the self-check was written go into it too.
function quadsimError(text) {
  QUADSIM_ERRORS.push(text);
  var pre = document.getElementById('quadsim-test');
  if (!pre) return;
  var check = pre.textContent ? JSON.parse(pre.textContent) : { ready: false };
  check.errors = QUADSIM_ERRORS;
  pre.textContent = JSON.stringify(check);
}
// Capture phase: a script or image that fails to load reports here too.
window.addEventListener('error', function (e) {
  quadsimError(e.message ? e.message + ' (' + (e.filename || '') + ':' + (e.lineno || 0) + ')'
                         : 'cannot load ' + (e.target && (e.target.src || e.target.href)));
}, true);
// What the policy blocked (an inline script or handler, a load from elsewhere) is an error of the page.
document.addEventListener('securitypolicyviolation', function (e) {
  quadsimError('Content-Security-Policy blocked ' + (e.blockedURI || 'inline code') + ' (' + e.violatedDirective + ')');
});
(function () {
  var original = console.error;
  console.error = function () { quadsimError(Array.prototype.join.call(arguments, ' ')); original.apply(console, arguments); };
})();
