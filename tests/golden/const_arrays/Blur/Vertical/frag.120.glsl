#version 120

const vec2 _61[5] = vec2[](vec2(-2.0, 0.0), vec2(-1.0, 0.0), vec2(0.0), vec2(1.0, 0.0), vec2(2.0, 0.0));
const float _81[5] = float[](0.0625, 0.25, 0.375, 0.25, 0.0625);

uniform vec4 Globals[2];
uniform sampler2D sourceSampler;

varying vec2 v_TEXCOORD0;
vec3 luma;

void main()
{
    luma = vec3(0.2989999949932098388671875, 0.58700001239776611328125, 0.114000000059604644775390625);
    vec4 _181;
    _181 = vec4(0.0);
    for (int _180 = 0; _180 < 5; )
    {
        _181 += (texture2D(sourceSampler, _61[_180].yx * Globals[0].xy + v_TEXCOORD0) * _81[_180]);
        _180++;
        continue;
    }
    float _172 = dot(_181.xyz, luma);
    gl_FragData[0] = vec4(_172, _172, _172, _181.w);
}

