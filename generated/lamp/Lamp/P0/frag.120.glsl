#version 120

uniform vec4 Globals[16];
uniform sampler2D smp0;

varying vec2 v_TEXCOORD0;
varying vec4 v_TEXCOORD1;
varying vec3 v_TEXCOORD2;

void main()
{
    vec3 _162 = v_TEXCOORD1.xyz - Globals[8].xyz;
    vec4 _178 = texture2D(smp0, v_TEXCOORD0);
    gl_FragData[0] = (_178 * (dot(v_TEXCOORD2, normalize(_162)) * (1.0 - clamp(pow(length(_162), Globals[9].w) * Globals[10].x, 0.0, 1.0)))) * Globals[11] + ((Globals[12] * 0.5) * _178);
}

