#version 120

uniform vec4 Globals[32];
uniform sampler2D sourceSampler;

varying vec2 v_TEXCOORD0;

void main()
{
    vec4 _127;
    _127 = vec4(0.0);
    for (int _126 = 0; _126 < 15; )
    {
        _127 += (texture2D(sourceSampler, v_TEXCOORD0 + Globals[_126 * 1 + 1].xy) * Globals[_126 * 1 + 16].x);
        _126++;
        continue;
    }
    gl_FragData[0] = _127;
}

