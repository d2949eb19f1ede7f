#version 120

uniform vec4 Globals[15];
uniform sampler2D smp0;

varying vec2 v_TEXCOORD0;
varying vec4 v_TEXCOORD1;
varying vec3 v_TEXCOORD2;

void main()
{
    vec3 _226 = v_TEXCOORD1.xyz - Globals[8].xyz;
    vec3 _231 = normalize((vec4(0.0, 1.0, 0.0, 0.0) * mat4(Globals[0], Globals[1], Globals[2], Globals[3])).xyz);
    float _234 = dot(_226, _231);
    float _272 = (-Globals[13].y) * abs(2.0 * fract(v_TEXCOORD0.y * Globals[13].x) + (-1.0)) + 1.0;
    vec4 _276 = texture2D(smp0, v_TEXCOORD0);
    gl_FragData[0] = (_276 * ((dot(v_TEXCOORD2, normalize(_226)) * (1.0 - clamp(pow(length(((_226 - (_231 * _234)) / vec3(Globals[13].z)) + (_231 * _234)), Globals[9].w) * Globals[10].x, 0.0, 1.0))) * _272)) * Globals[11] + (((Globals[12] * 0.5) * _276) * (0.25 * _272 + 0.75));
}

