/* The JSON writer (io/json.h): hostile strings (quotes, backslashes, every control byte, DEL,
 * invalid UTF-8 of each kind) escape to exact expected text, valid UTF-8 passes through, numbers
 * that are not finite become null, nesting and misuse are caught, and the metadata block names
 * the version, revision and machine. Whether the output is valid JSON is checked by python3's
 * json module in tests/cli/test_json.sh, an independent parser. */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <cmocka.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "io/json.h"

static void esc_is(const char *src, size_t len, const char *want)
{
    char b[512];
    size_t need = lt_json_escape(b, sizeof b, src, len);
    if (strcmp(b, want) != 0) fail_msg("escape gave '%s', want '%s'", b, want);
    assert_int_equal(need, strlen(want));
}

static void test_escape(void **state)
{
    (void)state;
    esc_is("plain", 5, "plain");
    esc_is("a\"b", 3, "a\\\"b");
    esc_is("C:\\dir\\", 7, "C:\\\\dir\\\\");
    esc_is("\"\\\"", 3, "\\\"\\\\\\\"");
    esc_is("l1\nl2\r\t\b\f", 9, "l1\\nl2\\r\\t\\b\\f");
    esc_is("\x01\x1f\x7f", 3, "\\u0001\\u001f\\u007f");
    esc_is("nul\0in", 6, "nul\\u0000in"); /* an explicit length carries a NUL through */
    /* every control byte is escaped: none survives raw */
    for (int c = 0; c < 0x20; c++) {
        char s[2] = {(char)c, 0}, b[16];
        lt_json_escape(b, sizeof b, s, 1);
        assert_true(b[0] == '\\');
    }
    /* valid UTF-8 passes through: 2, 3 and 4 bytes, the last code point */
    esc_is("\xc3\xa9t\xc3\xa9", 5, "\xc3\xa9t\xc3\xa9");
    esc_is("\xe2\x82\xac", 3, "\xe2\x82\xac");
    esc_is("\xf0\x9f\x98\x80", 4, "\xf0\x9f\x98\x80");
    esc_is("\xf4\x8f\xbf\xbf", 4, "\xf4\x8f\xbf\xbf");
    /* invalid UTF-8: each offending byte becomes U+FFFD and the text after it survives */
    esc_is("\xff", 1, "\\ufffd");
    esc_is("a\x80z", 3, "a\\ufffdz");                            /* a lone continuation byte */
    esc_is("\xc0\xaf", 2, "\\ufffd\\ufffd");                     /* overlong '/' */
    esc_is("\xe0\x80\xaf", 3, "\\ufffd\\ufffd\\ufffd");          /* overlong, 3 bytes */
    esc_is("\xed\xa0\x80", 3, "\\ufffd\\ufffd\\ufffd");          /* a UTF-16 surrogate */
    esc_is("\xf4\x90\x80\x80", 4, "\\ufffd\\ufffd\\ufffd\\ufffd"); /* above U+10FFFF */
    esc_is("\xe2\x82", 2, "\\ufffd\\ufffd");                     /* truncated at the end */
    esc_is("\xe2\x82\"", 3, "\\ufffd\\ufffd\\\"");               /* truncated before a quote */
    /* a too-small buffer truncates at a character boundary and still reports the full need */
    char b[6];
    assert_int_equal(lt_json_escape(b, sizeof b, "ab\"cd", 5), 6);
    assert_string_equal(b, "ab\\\"c");
    assert_int_equal(lt_json_escape(b, 4, "a\"", 2), 3);
    assert_string_equal(b, "a\\\"");
    assert_int_equal(lt_json_escape(b, 3, "a\"", 2), 3);
    assert_string_equal(b, "a"); /* not half an escape */
}

static void test_document(void **state)
{
    (void)state;
    lt_json j;
    lt_json_init(&j);
    lt_json_object(&j, NULL);
    lt_json_str(&j, "na\"me", "x\\y\n");
    lt_json_num(&j, "pi", 3.25);
    lt_json_num(&j, "inf", INFINITY);
    lt_json_num(&j, "nan", NAN);
    lt_json_num(&j, "negzero", -0.0);
    lt_json_numf(&j, "short", 1.0 / 3.0, 4);
    lt_json_int(&j, "neg", -7);
    lt_json_uint(&j, "big", 18446744073709551615ull);
    lt_json_bool(&j, "t", 1);
    lt_json_null(&j, "z");
    lt_json_str(&j, "nullstr", NULL);
    lt_json_array(&j, "list");
    lt_json_int(&j, NULL, 1);
    lt_json_object(&j, NULL);
    lt_json_end(&j);
    lt_json_array(&j, NULL);
    lt_json_end(&j);
    lt_json_end(&j);
    assert_null(lt_json_text(&j, NULL)); /* still open */
    lt_json_end(&j);
    size_t n;
    const char *t = lt_json_text(&j, &n);
    assert_non_null(t);
    const char *want = "{\n"
                       "  \"na\\\"me\": \"x\\\\y\\n\",\n"
                       "  \"pi\": 3.25,\n"
                       "  \"inf\": null,\n"
                       "  \"nan\": null,\n"
                       "  \"negzero\": 0,\n"
                       "  \"short\": 0.3333,\n"
                       "  \"neg\": -7,\n"
                       "  \"big\": 18446744073709551615,\n"
                       "  \"t\": true,\n"
                       "  \"z\": null,\n"
                       "  \"nullstr\": null,\n"
                       "  \"list\": [\n"
                       "    1,\n"
                       "    {},\n"
                       "    []\n"
                       "  ]\n"
                       "}\n";
    if (strcmp(t, want) != 0) fail_msg("got:\n%s\nwant:\n%s", t, want);
    assert_int_equal(n, strlen(want));
    /* numbers round-trip at 17 digits */
    lt_json_free(&j);
    lt_json_init(&j);
    lt_json_array(&j, NULL);
    lt_json_num(&j, NULL, 0.1);
    lt_json_end(&j);
    double back = 0;
    assert_int_equal(sscanf(lt_json_text(&j, NULL), "[\n  %lf", &back), 1);
    assert_true(back == 0.1);
    lt_json_free(&j);
}

static void test_misuse(void **state)
{
    (void)state;
    lt_json j;
    /* a key inside an array */
    lt_json_init(&j);
    lt_json_array(&j, NULL);
    lt_json_int(&j, "k", 1);
    lt_json_end(&j);
    assert_null(lt_json_text(&j, NULL));
    lt_json_free(&j);
    /* no key inside an object */
    lt_json_init(&j);
    lt_json_object(&j, NULL);
    lt_json_int(&j, NULL, 1);
    lt_json_end(&j);
    assert_null(lt_json_text(&j, NULL));
    lt_json_free(&j);
    /* one end too many */
    lt_json_init(&j);
    lt_json_object(&j, NULL);
    lt_json_end(&j);
    lt_json_end(&j);
    assert_null(lt_json_text(&j, NULL));
    lt_json_free(&j);
    /* two top-level values */
    lt_json_init(&j);
    lt_json_object(&j, NULL);
    lt_json_end(&j);
    lt_json_object(&j, NULL);
    lt_json_end(&j);
    assert_null(lt_json_text(&j, NULL));
    lt_json_free(&j);
    /* deeper than the limit */
    lt_json_init(&j);
    for (int i = 0; i <= LT_JSON_MAX_DEPTH; i++) lt_json_array(&j, NULL);
    for (int i = 0; i <= LT_JSON_MAX_DEPTH; i++) lt_json_end(&j);
    assert_null(lt_json_text(&j, NULL));
    char err[256];
    assert_int_equal(lt_json_write_file(&j, "/tmp/never-written.json", err, sizeof err), -1);
    assert_non_null(strstr(err, "never-written.json"));
    lt_json_free(&j);
    /* nothing written at all */
    lt_json_init(&j);
    assert_null(lt_json_text(&j, NULL));
    lt_json_free(&j);
}

static void test_meta(void **state)
{
    (void)state;
    lt_json j;
    lt_json_init(&j);
    lt_json_object(&j, NULL);
    lt_json_meta(&j, "lutra-test/1", &(lt_json_meta_info){.scene = "my \"scene\"", .env = "dir\\x.hdr", .threads = 3});
    lt_json_end(&j);
    const char *t = lt_json_text(&j, NULL);
    assert_non_null(t);
    const char *must[] = {"\"schema\": \"lutra-test/1\"", "\"version\": \"" LT_VERSION "\"", "\"revision\": \"", /* not LT_GITREV: objects keep the revision they were built at */
                          "\"machine\": {", "\"arch\": \"" LT_ARCH "\"", "\"cores_online\": ", "\"simd\": \"",
                          "\"threads\": 3", "\"scene\": \"my \\\"scene\\\"\"", "\"environment\": \"dir\\\\x.hdr\""};
    for (size_t i = 0; i < sizeof must / sizeof must[0]; i++)
        if (!strstr(t, must[i])) fail_msg("meta lacks %s:\n%s", must[i], t);
    lt_json_free(&j);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_escape),
        cmocka_unit_test(test_document),
        cmocka_unit_test(test_misuse),
        cmocka_unit_test(test_meta),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
