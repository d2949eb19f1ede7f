#version 120

const vec2 _61[5] = vec2[](vec2(-2.0, 0.0), vec2(-1.0, 0.0), vec2(0.0), vec2(1.0, 0.0), vec2(2.0, 0.0));
const float _80[5] = float[](0.0625, 0.25, 0.375, 0.25, 0.0625);

uniform vec4 Globals[2];
uniform sampler2D sourceSampler;

varying vec2 v_TEXCOORD0;

void main()
{
    vec4 _159;
    _159 = vec4(0.0);
    for (int _158 = 0; _158 < 5; )
    {
        _159 += (texture2D(sourceSampler, _61[_158] * Globals[0].xy + v_TEXCOORD0) * _80[_158]);
        _158++;
        continue;
    }
    gl_FragData[0] = _159 * 1.0;
}

